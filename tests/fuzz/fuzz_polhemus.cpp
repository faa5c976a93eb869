// Fuzz target: the Polhemus binary record decoder never crashes; poses are finite and unit.
#include <cmath>

#include "drivers/polhemus_usb/polhemus_decoder.hpp"
#include "tests/fuzz/fuzz_input.hpp"

using namespace handd::drivers;
using namespace handd::drivers::polhemus_usb;

extern "C" const char* const kFuzzCaptureKind = "polhemus";

// Config bit 0: the Liberty's output list (time stamp and frame count first).
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const auto in = handd::fuzz::splitInput(data, size);
    const DecoderConfig config{(in.config & 1) != 0};
    Decoder d(config);
    std::uint64_t bytes_in_records = 0;
    handd::fuzz::feedChunks(d, in, [&](const Record& r) {
        bytes_in_records += kHeaderBytes + r.payload;
        handd::fuzz::require(r.payload <= kMaxPayload);
        handd::fuzz::require(r.station >= 0 && r.station <= kMaxStations);
        if (r.kind != Record::Kind::Pose)
            return;
        handd::fuzz::require(r.station >= 1 && r.payload == config.payloadBytes());
        for (double c : r.position_m)
            handd::fuzz::require(std::isfinite(c) && std::abs(c) <= 100.0);
        double norm = 0;
        for (double c : r.orientation)
            norm += c * c;
        handd::fuzz::require(std::abs(norm - 1.0) < 1e-9 && r.orientation[0] >= 0.0);
        handd::fuzz::require(r.stamp_ms.has_value() == config.stamp_and_frame);
    });
    handd::fuzz::require(bytes_in_records <= in.stream.size());
    return 0;
}
