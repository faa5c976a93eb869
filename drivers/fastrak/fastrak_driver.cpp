// The Fastrak factory: spec keys, the serial runner.
#include "drivers/fastrak/fastrak.hpp"

#include <vector>

#include "drivers/common/runner_drivers.hpp"
#include "drivers/fastrak/fastrak_control.hpp"
#include "drivers/transport/serial_stream.hpp"

namespace handd::drivers::fastrak {

std::span<const SpecKey> specKeys() {
    static const std::vector<SpecKey> keys{
        baudKey(9600),
        integerKey("station", 1, 4, 1, "the station whose pose is reported"),
        choiceKey("format", {"binary", "ascii"}, "binary", "record format ('f' or 'F')"),
    };
    return keys;
}

std::unique_ptr<TrackerDriver> makeTracker(std::string_view spec) {
    const ParsedSpec parsed = parseSpec(spec, "fastrak", specKeys());
    LinkConfig config;
    config.station = static_cast<int>(parsed.integer("station"));
    config.binary = parsed.choice("format") == "binary";
    const transport::SerialSettings serial{static_cast<unsigned>(parsed.integer("baud"))};
    return std::make_unique<RunnerTracker>(
        parsed.text, [path = parsed.path, serial] { return transport::openSerial(path, serial); },
        [config](TrackerEmitter& emitter) { return makeLink(config, emitter); });
}

} // namespace handd::drivers::fastrak
