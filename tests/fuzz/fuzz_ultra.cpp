// Fuzz target: the Data Glove Ultra report decoder never crashes; readings stay 12-bit.
#include "drivers/fivedt/ultra_decoder.hpp"
#include "tests/fuzz/fuzz_input.hpp"

using namespace handd::drivers::fivedt;

extern "C" const char* const kFuzzCaptureKind = "5dt-usb";

// Config bit 0: five sensors; bit 1: reports one byte longer (a report id in front). The
// chunk byte is the report size.
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const auto in = handd::fuzz::splitInput(data, size);
    const int sensors = in.config & 1 ? 5 : 14;
    const std::size_t report = in.chunk + ((in.config & 2) ? 1 : 0);
    UltraDecoder d(sensors);
    std::uint64_t reports = 0;
    std::uint64_t readings = 0;
    for (std::size_t i = 0; i < in.stream.size(); i += report, ++reports) {
        const auto r = d.decode(in.stream.subspan(i, std::min(report, in.stream.size() - i)));
        if (!r)
            continue;
        ++readings;
        handd::fuzz::require(r->count == sensors);
        for (int k = 0; k < r->count; ++k)
            handd::fuzz::require(r->values[static_cast<std::size_t>(k)] <= kUltraMaxValue);
    }
    handd::fuzz::require(readings + d.refused() == reports);
    handd::fuzz::require(d.resyncs() <= d.refused());
    return 0;
}
