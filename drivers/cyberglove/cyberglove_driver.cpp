// The CyberGlove factory: spec keys, the layout from the channel count, the serial runner.
#include "drivers/cyberglove/cyberglove.hpp"

#include <vector>

#include "drivers/common/runner_drivers.hpp"
#include "drivers/cyberglove/cyberglove_control.hpp"
#include "drivers/transport/serial_stream.hpp"

namespace handd::drivers::cyberglove {

std::span<const SpecKey> specKeys() {
    static const std::vector<SpecKey> keys{
        baudKey(115200),
        integerSetKey("channels", {18, 22}, 22, "sensors of the glove (layout cyberglove18/22)"),
        choiceKey("mode", {"stream", "poll"}, "stream", "'S' stream, or one 'G' per reading"),
        integerKey("rate", 2, 150, 100, "stream records per second (the glove's period)"),
        integerSetKey("timestamp", {0, 1}, 0, "ask for the glove's 5-byte time stamp ('D')"),
        integerSetKey("status", {0, 1}, 0, "ask for the status byte ('U')"),
    };
    return keys;
}

std::unique_ptr<GloveDriver> makeGlove(std::string_view spec) {
    const ParsedSpec parsed = parseSpec(spec, "cyberglove", specKeys());
    LinkConfig config;
    config.channels = static_cast<int>(parsed.integer("channels"));
    config.poll = parsed.choice("mode") == "poll";
    config.rate_hz = static_cast<int>(parsed.integer("rate"));
    config.timestamp = parsed.integer("timestamp") != 0;
    config.status = parsed.integer("status") != 0;
    const transport::SerialSettings serial{static_cast<unsigned>(parsed.integer("baud"))};
    GloveInfo info{parsed.text, config.channels == 18 ? "cyberglove18" : "cyberglove22",
                   config.channels};
    return std::make_unique<RunnerGlove>(
        std::move(info),
        [path = parsed.path, serial] { return transport::openSerial(path, serial); },
        [config](GloveEmitter& emitter) { return makeLink(config, emitter); });
}

} // namespace handd::drivers::cyberglove
