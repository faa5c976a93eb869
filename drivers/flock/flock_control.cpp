// Flock control: the known start-up sequence, the checks it allows, then the stream.
#include "drivers/flock/flock_control.hpp"

#include <string>

#include "drivers/common/command_io.hpp"
#include "drivers/flock/flock_decoder.hpp"

namespace handd::drivers::flock {
namespace {

using namespace std::chrono_literals;
constexpr auto kReplyTimeout = 500ms;
constexpr auto kAutoConfigWait = 300ms;

class FlockLink final : public DeviceLink {
public:
    FlockLink(const LinkConfig& config, TrackerEmitter& emitter)
        : config_(config)
        , emitter_(emitter) {}

    void begin(ByteStream& stream, LinkContext& ctx) override {
        reset(stream, ctx);
        sendText(stream, "B"); // point mode: ends a stream left running by a previous owner
        drainQuiet(stream, ctx, 50ms, 500ms);
        const bool group = config_.birds > 1;
        if (group) {
            sendBytes(stream, {'P', kParamAutoConfig, static_cast<std::uint8_t>(config_.birds)});
            ctx.sleepFor(kAutoConfigWait);
            drainQuiet(stream, ctx, 20ms, 200ms);
            sendBytes(stream, {'P', kParamGroupMode, 1});
        }
        for (int a = 1; a <= config_.birds; ++a) {
            command(stream, a, {formatCommand(config_.format)});
            command(stream, a, {'L', config_.hemisphere.axis, config_.hemisphere.sign});
        }
        if (group)
            checkSystemStatus(examine(stream, ctx, kParamSystemStatus));
        const Bytes scaling = examine(stream, ctx, kParamPositionScaling);
        const int position_scaling = scaling[0] | (scaling[1] << 8);
        const std::uint8_t code = examine(stream, ctx, kParamErrorCode)[0];
        if (code != 0)
            ctx.deviceError("device error",
                            "Flock error code " + std::to_string(code) + " (O 10) at start-up");
        decoder_.emplace(
            DecoderConfig{config_.format, group, rangeInches(config_.ert, position_scaling)});
        sendText(stream, "@");
    }

    void consume(std::span<const std::uint8_t> bytes, std::int64_t host_ns,
                 LinkContext& ctx) override {
        const std::uint64_t resyncs_before = decoder_->resyncs();
        feedDecoder(*decoder_, bytes, [&](const Record& r) {
            if (config_.birds > 1 && r.address != config_.bird)
                return;
            TrackerSample sample;
            sample.device_time_ns = host_ns;
            sample.position = r.position_m;
            sample.orientation = r.orientation;
            emitter_.emit(sample, ctx);
        });
        ctx.health().addResyncs(decoder_->resyncs() - resyncs_before);
    }

    void end(ByteStream& stream) noexcept override {
        try {
            sendText(stream, "B");
        } catch (...) {
        }
    }

private:
    // RTS high 1 s, low, then 2 s for the firmware: only where the port has the line.
    void reset(ByteStream& stream, LinkContext& ctx) {
        if (!config_.rts_reset || !stream.setRts(true))
            return;
        ctx.sleepFor(1000ms);
        stream.setRts(false);
        ctx.sleepFor(2000ms);
    }

    // A command to one bird: addressed on an FBB, plain for a standalone bird.
    void command(ByteStream& stream, int address, std::initializer_list<std::uint8_t> bytes) {
        Bytes out = config_.birds > 1 ? addressPrefix(address) : Bytes{};
        out.insert(out.end(), bytes);
        sendBytes(stream, out);
    }

    static Bytes examine(ByteStream& stream, LinkContext& ctx, std::uint8_t param) {
        sendBytes(stream, {'O', param});
        return readExact(stream, ctx, *examineReplyBytes(param), kReplyTimeout,
                         "O " + std::to_string(param));
    }

    void checkSystemStatus(const Bytes& status) const {
        const std::uint8_t mine = status[static_cast<std::size_t>(config_.bird - 1)];
        if (!(mine & kBirdAccessible) || !(mine & kBirdReceiver))
            throw DeviceError(
                "configuration",
                "bird " + std::to_string(config_.bird) +
                    " is not an accessible bird with a receiver (O 36: " + hexBytes(status) + ")");
    }

    LinkConfig config_;
    TrackerEmitter& emitter_;
    std::optional<Decoder> decoder_;
};

} // namespace

std::unique_ptr<DeviceLink> makeLink(const LinkConfig& config, TrackerEmitter& emitter) {
    return std::make_unique<FlockLink>(config, emitter);
}

} // namespace handd::drivers::flock
