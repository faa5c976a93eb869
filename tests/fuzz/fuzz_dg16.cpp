// Fuzz target: the Data Glove 16 decoder never crashes nor emits more than the bytes allow.
#include "drivers/fivedt/dg16_decoder.hpp"
#include "tests/fuzz/fuzz_input.hpp"

using namespace handd::drivers::fivedt;

extern "C" const char* const kFuzzCaptureKind = "5dt/16";

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const auto in = handd::fuzz::splitInput(data, size);
    Dg16Decoder d;
    std::size_t bytes = 0;
    handd::fuzz::feedChunks(d, in, [&](const Dg16Event& e) {
        bytes += e.kind == Dg16Event::Kind::Data ? kDg16DataBytes : kDg16InfoBytes;
    });
    handd::fuzz::require(bytes <= in.stream.size());
    return 0;
}
