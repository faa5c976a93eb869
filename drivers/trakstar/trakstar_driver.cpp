// The trakSTAR factory: spec keys, the driver on libusb, the sensor claim.
#include <vector>

#include "drivers/trakstar/trakstar.hpp"
#include "drivers/trakstar/trakstar_control.hpp"

namespace handd::drivers::trakstar {

std::span<const SpecKey> specKeys() {
    static const std::vector<SpecKey> keys{
        integerKey("sensor", 1, 4, 1, "the sensor port whose pose is reported"),
        choiceKey("format", {"angles", "matrix"}, "angles",
                  "POSITION/ANGLES (12-byte) or POSITION/MATRIX (24-byte) records"),
        choiceKey("hemisphere", {"forward", "aft", "upper", "lower", "left", "right"}, "forward",
                  "the transmitter hemisphere the sensor stays in"),
        textKey("serial", "the tracker's USB serial number (default: the first one found)"),
        usbPortKey("port", "the USB port the tracker is plugged into (default: any)"),
    };
    return keys;
}

namespace {

std::unique_ptr<TrackerDriver> make(std::string_view spec, std::span<const int> sensors) {
    const ParsedSpec parsed = parseSpec(spec, "trakstar-usb", specKeys(), SpecPath::None);
    LinkConfig config;
    config.sensors = {static_cast<int>(parsed.integer("sensor"))};
    if (!sensors.empty()) {
        for (int s : sensors)
            if (s < 1 || s > 4)
                throw SpecError(parsed.text, "sensor",
                                "key \"sensor\": " + std::to_string(s) + " is not a port 1..4");
        config.sensors.assign(sensors.begin(), sensors.end());
    }
    config.format =
        parsed.choice("format") == "matrix" ? Format::PositionMatrix : Format::PositionAngles;
    config.hemisphere = ascension::hemisphereNamed(parsed.choice("hemisphere"));
    return makeTrackerOn(parsed.text, config,
                         usbMatch(parsed.textValue("serial"), parsed.textValue("port")),
                         transport::openUsb);
}

} // namespace

std::unique_ptr<TrackerDriver> makeTracker(std::string_view spec) {
    return make(spec, {});
}

std::unique_ptr<TrackerDriver> makeTracker(std::string_view spec, std::span<const int> sensors) {
    if (sensors.empty())
        throw SpecError(std::string(spec), "sensor", "no sensor to report");
    return make(spec, sensors);
}

SensorClaim claimSensor(std::string_view spec) {
    const ParsedSpec parsed = parseSpec(spec, "trakstar-usb", specKeys(), SpecPath::None);
    return claimOf(parsed,
                   "trakstar-usb?serial=" + parsed.textValue("serial") +
                       "&port=" + parsed.textValue("port"),
                   "sensor", {"serial", "port"});
}

} // namespace handd::drivers::trakstar
