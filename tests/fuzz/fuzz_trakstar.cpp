// Fuzz target: the trakSTAR decoder never crashes; positions stay in range, quaternions unit.
#include <cmath>

#include "drivers/trakstar/trakstar_decoder.hpp"
#include "tests/fuzz/fuzz_input.hpp"

using namespace handd::drivers;
using namespace handd::drivers::trakstar;

extern "C" const char* const kFuzzCaptureKind = "trakstar";

// Config bit 0: POSITION/MATRIX; bits 1-2: the range (36, 72, 144, 36 in).
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const auto in = handd::fuzz::splitInput(data, size);
    const double ranges[] = {36.0, 72.0, 144.0, 36.0};
    const DecoderConfig config{in.config & 1 ? Format::PositionMatrix : Format::PositionAngles,
                               ranges[(in.config >> 1) & 3]};
    Decoder d(config);
    std::uint64_t records = 0;
    handd::fuzz::feedChunks(d, in, [&](const Record& r) {
        ++records;
        const double max_m = config.range_in * kMetresPerInch;
        for (double c : r.position_m)
            handd::fuzz::require(std::isfinite(c) && std::abs(c) <= max_m);
        double norm = 0;
        for (double c : r.orientation)
            norm += c * c;
        handd::fuzz::require(std::abs(norm - 1.0) < 1e-9 && r.orientation[0] >= 0.0);
    });
    handd::fuzz::require(records * d.recordSize() <= in.stream.size());
    return 0;
}
