// Fuzz target: the Fastrak decoder never crashes and emits only plausible, finite poses.
#include <cmath>

#include "drivers/fastrak/fastrak_control.hpp"
#include "drivers/fastrak/fastrak_decoder.hpp"
#include "tests/fuzz/fuzz_input.hpp"

using namespace handd::drivers;
using namespace handd::drivers::fastrak;

extern "C" const char* const kFuzzCaptureKind = "fastrak";

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const auto in = handd::fuzz::splitInput(data, size);
    const bool binary = (in.config & 1) == 0;
    // Bit 1: the factory-default ASCII list (2,4,1), to fuzz the Euler item too.
    const std::vector<int> items =
        !binary && (in.config & 2) ? std::vector<int>{2, 4, 1} : outputItems(binary);
    Decoder d({binary, items, (in.config & 4) != 0});
    std::uint64_t records = 0;
    handd::fuzz::feedChunks(d, in, [&](const Record& r) {
        ++records;
        handd::fuzz::require(r.station >= 1 && r.station <= 4);
        for (double c : r.position_m)
            handd::fuzz::require(std::isfinite(c) && std::abs(c) <= 10.2);
        double norm = 0;
        for (double c : r.orientation)
            norm += c * c;
        handd::fuzz::require(std::abs(norm - 1.0) < 1e-9);
    });
    handd::fuzz::require(records * d.recordSize() <= in.stream.size());
    return 0;
}
