// The 5DT serial factory: spec keys, the layout from the model, the serial runner.
#include "drivers/fivedt/fivedt_serial.hpp"

#include <vector>

#include "drivers/common/runner_drivers.hpp"
#include "drivers/fivedt/fivedt_serial_control.hpp"
#include "drivers/transport/serial_stream.hpp"

namespace handd::drivers::fivedt {

std::span<const SpecKey> serialSpecKeys() {
    static const std::vector<SpecKey> keys{
        integerSetKey("model", {5, 16}, 5, "Data Glove 5 (layout 5dt5) or 16 (layout 5dt14)"),
        baudKey(19200),
    };
    return keys;
}

std::unique_ptr<GloveDriver> makeSerialGlove(std::string_view spec) {
    const ParsedSpec parsed = parseSpec(spec, "5dt", serialSpecKeys());
    SerialLinkConfig config;
    config.model = parsed.integer("model") == 16 ? SerialModel::Glove16 : SerialModel::Glove5;
    const auto baud = static_cast<unsigned>(parsed.integer("baud"));
    // The wireless Data Glove 5 is the one at 9600 baud; it takes no commands.
    config.wireless = config.model == SerialModel::Glove5 && baud == 9600;
    GloveInfo info = config.model == SerialModel::Glove16
                         ? GloveInfo{parsed.text, "5dt14", kDg16Channels}
                         : GloveInfo{parsed.text, "5dt5", 5};
    const transport::SerialSettings serial{baud};
    return std::make_unique<RunnerGlove>(
        std::move(info),
        [path = parsed.path, serial] { return transport::openSerial(path, serial); },
        [config](GloveEmitter& emitter) { return makeSerialLink(config, emitter); });
}

} // namespace handd::drivers::fivedt
