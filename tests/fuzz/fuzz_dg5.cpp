// Fuzz target: the Data Glove 5 decoder never crashes nor emits more than the bytes allow.
#include "drivers/fivedt/dg5_decoder.hpp"
#include "tests/fuzz/fuzz_input.hpp"

using namespace handd::drivers::fivedt;

extern "C" const char* const kFuzzCaptureKind = "5dt/5";

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const auto in = handd::fuzz::splitInput(data, size);
    Dg5Decoder d;
    std::uint64_t records = 0;
    handd::fuzz::feedChunks(d, in, [&](const Dg5Record& r) {
        ++records;
        handd::fuzz::require(!r.tail || d.recordLength() != 9);
    });
    handd::fuzz::require(records * 9 <= in.stream.size());
    handd::fuzz::require(d.recordLength() == 0 || d.recordLength() == 9 || d.recordLength() == 10);
    return 0;
}
