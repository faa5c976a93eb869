// The Flock factory: spec keys and their cross-checks, the serial runner, the sensor claim.
#include "drivers/flock/flock.hpp"

#include <vector>

#include "drivers/common/runner_drivers.hpp"
#include "drivers/flock/flock_control.hpp"
#include "drivers/transport/serial_stream.hpp"

namespace handd::drivers::flock {
namespace {

Hemisphere hemisphere(const std::string& name) {
    for (const Hemisphere& h : kHemispheres)
        if (h.name == name)
            return h;
    return kHemispheres[0];
}

void checkBird(const ParsedSpec& parsed, int bird, int birds) {
    if (bird < 1 || bird > birds)
        throw SpecError(parsed.text, "bird",
                        "key \"bird\": " + std::to_string(bird) +
                            " is not on an FBB of birds=" + std::to_string(birds));
}

} // namespace

std::span<const SpecKey> specKeys() {
    static const std::vector<SpecKey> keys{
        baudKey(115200),
        integerKey("birds", 1, 14, 1, "receivers on the FBB (1 without an ERC: a standalone bird)"),
        integerKey("bird", 1, 14, 1,
                   "the receiver whose pose is reported, 1..birds (its FBB address with ert=1: "
                   "bird+1)"),
        choiceKey("hemisphere", {"forward", "aft", "upper", "lower", "left", "right"}, "forward",
                  "the transmitter hemisphere the receiver stays in"),
        integerSetKey("ert", {0, 1}, 0,
                      "1: an extended-range controller is FBB unit 1, the receivers follow it "
                      "(144 in full scale)"),
        choiceKey("format", {"quaternion", "angles"}, "quaternion",
                  "POSITION/QUATERNION or POSITION/ANGLES records"),
        choiceKey("reset", {"rts", "none"}, "rts",
                  "raise RTS for 1 s then wait 2 s at each connection (ports with RTS)"),
        integerKey("autoconfig_ms", 300, 10000, 600,
                   "the pause before and after the FBB auto-configuration (P 50)"),
    };
    return keys;
}

namespace {

// The spec checked as a whole: its bird on its FBB, the FBB's units.
LinkConfig linkConfig(const ParsedSpec& parsed) {
    LinkConfig config;
    config.birds = static_cast<int>(parsed.integer("birds"));
    config.reported = {static_cast<int>(parsed.integer("bird"))};
    checkBird(parsed, config.reported[0], config.birds);
    config.ert = parsed.integer("ert") != 0;
    if (config.units() > static_cast<int>(kSystemStatusBytes))
        throw SpecError(parsed.text, "birds",
                        "key \"birds\": " + std::to_string(config.birds) +
                            " receivers and an ERC are more than the 14 units of an FBB");
    config.hemisphere = hemisphere(parsed.choice("hemisphere"));
    config.autoconfig_wait = std::chrono::milliseconds(parsed.integer("autoconfig_ms"));
    config.format =
        parsed.choice("format") == "angles" ? Format::PositionAngles : Format::PositionQuaternion;
    config.rts_reset = parsed.choice("reset") == "rts";
    return config;
}

std::unique_ptr<TrackerDriver> makeRunner(const ParsedSpec& parsed, const LinkConfig& config) {
    const transport::SerialSettings serial{static_cast<unsigned>(parsed.integer("baud"))};
    return std::make_unique<RunnerTracker>(
        parsed.text, [path = parsed.path, serial] { return transport::openSerial(path, serial); },
        [config](TrackerEmitter& emitter) { return makeLink(config, emitter); });
}

} // namespace

std::unique_ptr<TrackerDriver> makeTracker(std::string_view spec) {
    const ParsedSpec parsed = parseSpec(spec, "flock", specKeys());
    return makeRunner(parsed, linkConfig(parsed));
}

std::unique_ptr<TrackerDriver> makeTracker(std::string_view spec, std::span<const int> birds) {
    const ParsedSpec parsed = parseSpec(spec, "flock", specKeys());
    LinkConfig config = linkConfig(parsed);
    if (birds.empty())
        throw SpecError(parsed.text, "bird", "no bird to report");
    for (int bird : birds)
        checkBird(parsed, bird, config.birds);
    config.reported.assign(birds.begin(), birds.end());
    return makeRunner(parsed, config);
}

SensorClaim claimSensor(std::string_view spec) {
    const ParsedSpec parsed = parseSpec(spec, "flock", specKeys());
    linkConfig(parsed); // the checks of makeTracker: bird within birds, the FBB's units
    return claimOf(parsed, "flock:" + devicePath(parsed.path), "bird");
}

} // namespace handd::drivers::flock
