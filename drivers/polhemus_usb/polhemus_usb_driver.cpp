// The Liberty and Patriot factories: spec keys, hemisphere, libusb opener, sensor claim.
#include <vector>

#include "drivers/polhemus_usb/polhemus_decoder.hpp"
#include "drivers/polhemus_usb/polhemus_usb.hpp"
#include "drivers/polhemus_usb/polhemus_usb_control.hpp"

namespace handd::drivers::polhemus_usb {
namespace {

std::vector<SpecKey> keys(long stations) {
    return {
        integerKey("station", 1, stations, 1, "the station (sensor port) whose pose is reported"),
        choiceKey("hemisphere", {"forward", "aft", "upper", "lower", "left", "right"}, "forward",
                  "the transmitter hemisphere the sensor stays in (H*)"),
        textKey("serial", "the tracker's USB serial number (default: the first one found)"),
        usbPortKey("port", "the USB port the tracker is plugged into (default: any)"),
    };
}

// The sensor's side of the transmitter as H*'s vector (Polhemus: +Z down).
std::array<int, 3> hemisphereVector(const std::string& name) {
    if (name == "aft")
        return {-1, 0, 0};
    if (name == "upper")
        return {0, 0, -1};
    if (name == "lower")
        return {0, 0, 1};
    if (name == "left")
        return {0, -1, 0};
    if (name == "right")
        return {0, 1, 0};
    return {1, 0, 0};
}

std::unique_ptr<TrackerDriver> make(std::string_view spec, Model model, std::string_view kind,
                                    std::span<const SpecKey> spec_keys,
                                    std::span<const int> stations) {
    const ParsedSpec parsed = parseSpec(spec, kind, spec_keys, SpecPath::None);
    LinkConfig config;
    config.model = model;
    config.stations = {static_cast<int>(parsed.integer("station"))};
    if (!stations.empty()) {
        const long most = spec_keys[0].max; // the station key's range is the model's
        for (int s : stations)
            if (s < 1 || s > most)
                throw SpecError(parsed.text, "station",
                                "key \"station\": " + std::to_string(s) + " is not a station 1.." +
                                    std::to_string(most));
        config.stations.assign(stations.begin(), stations.end());
    }
    config.hemisphere = hemisphereVector(parsed.choice("hemisphere"));
    return makeTrackerOn(parsed.text, config,
                         usbMatch(model, parsed.textValue("serial"), parsed.textValue("port")),
                         transport::openUsb);
}

// The USB device as the spec finds it: by serial and port, either of which may be "any".
SensorClaim claim(std::string_view spec, std::string_view kind,
                  std::span<const SpecKey> spec_keys) {
    const ParsedSpec parsed = parseSpec(spec, kind, spec_keys, SpecPath::None);
    const std::string device = std::string(kind) + "?serial=" + parsed.textValue("serial") +
                               "&port=" + parsed.textValue("port");
    return claimOf(parsed, device, "station", {"serial", "port"});
}

} // namespace

std::span<const SpecKey> libertySpecKeys() {
    static const std::vector<SpecKey> k = keys(kMaxStations);
    return k;
}

std::span<const SpecKey> patriotSpecKeys() {
    static const std::vector<SpecKey> k = keys(2);
    return k;
}

std::unique_ptr<TrackerDriver> makeLibertyTracker(std::string_view spec) {
    return make(spec, Model::Liberty, "liberty-usb", libertySpecKeys(), {});
}

std::unique_ptr<TrackerDriver> makePatriotTracker(std::string_view spec) {
    return make(spec, Model::Patriot, "patriot-usb", patriotSpecKeys(), {});
}

std::unique_ptr<TrackerDriver> makeLibertyTracker(std::string_view spec,
                                                  std::span<const int> stations) {
    if (stations.empty())
        throw SpecError(std::string(spec), "station", "no station to report");
    return make(spec, Model::Liberty, "liberty-usb", libertySpecKeys(), stations);
}

std::unique_ptr<TrackerDriver> makePatriotTracker(std::string_view spec,
                                                  std::span<const int> stations) {
    if (stations.empty())
        throw SpecError(std::string(spec), "station", "no station to report");
    return make(spec, Model::Patriot, "patriot-usb", patriotSpecKeys(), stations);
}

SensorClaim claimLibertySensor(std::string_view spec) {
    return claim(spec, "liberty-usb", libertySpecKeys());
}

SensorClaim claimPatriotSensor(std::string_view spec) {
    return claim(spec, "patriot-usb", patriotSpecKeys());
}

} // namespace handd::drivers::polhemus_usb
