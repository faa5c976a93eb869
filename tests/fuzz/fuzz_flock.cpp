// Fuzz target: the Flock decoder never crashes; positions stay in range, quaternions unit.
#include <cmath>

#include "drivers/flock/flock_decoder.hpp"
#include "tests/fuzz/fuzz_input.hpp"

using namespace handd::drivers;
using namespace handd::drivers::flock;

extern "C" const char* const kFuzzCaptureKind = "flock";

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const auto in = handd::fuzz::splitInput(data, size);
    const double ranges[] = {36.0, 72.0, 144.0, 36.0};
    const DecoderConfig config{in.config & 1 ? Format::PositionAngles : Format::PositionQuaternion,
                               (in.config & 2) != 0, ranges[(in.config >> 2) & 3]};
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
        handd::fuzz::require(config.group ? (r.address >= 1 && r.address <= 31) : r.address == 0);
    });
    handd::fuzz::require(records * d.recordSize() <= in.stream.size());
    return 0;
}
