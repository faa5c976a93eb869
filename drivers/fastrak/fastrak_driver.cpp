// The Fastrak factory: spec keys, the serial runner, the sensor claim.
#include "drivers/fastrak/fastrak.hpp"

#include <vector>

#include "drivers/common/runner_drivers.hpp"
#include "drivers/fastrak/fastrak_control.hpp"
#include "drivers/fastrak/fastrak_protocol.hpp"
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

namespace {

std::unique_ptr<TrackerDriver> makeRunner(const ParsedSpec& parsed, std::vector<int> stations) {
    LinkConfig config;
    config.stations = std::move(stations);
    config.binary = parsed.choice("format") == "binary";
    const transport::SerialSettings serial{static_cast<unsigned>(parsed.integer("baud"))};
    return std::make_unique<RunnerTracker>(
        parsed.text, [path = parsed.path, serial] { return transport::openSerial(path, serial); },
        [config](TrackerEmitter& emitter) { return makeLink(config, emitter); });
}

} // namespace

std::unique_ptr<TrackerDriver> makeTracker(std::string_view spec) {
    const ParsedSpec parsed = parseSpec(spec, "fastrak", specKeys());
    return makeRunner(parsed, {static_cast<int>(parsed.integer("station"))});
}

std::unique_ptr<TrackerDriver> makeTracker(std::string_view spec, std::span<const int> stations) {
    const ParsedSpec parsed = parseSpec(spec, "fastrak", specKeys());
    if (stations.empty())
        throw SpecError(parsed.text, "station", "no station to report");
    for (int s : stations)
        if (s < 1 || s > kMaxStations)
            throw SpecError(parsed.text, "station",
                            "key \"station\": " + std::to_string(s) + " is not a station 1..4");
    return makeRunner(parsed, {stations.begin(), stations.end()});
}

SensorClaim claimSensor(std::string_view spec) {
    const ParsedSpec parsed = parseSpec(spec, "fastrak", specKeys());
    return claimOf(parsed, "fastrak:" + devicePath(parsed.path), "station");
}

} // namespace handd::drivers::fastrak
