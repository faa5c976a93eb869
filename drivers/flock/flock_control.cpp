// Flock control: the known start-up sequence, the checks it allows, then the stream.
#include "drivers/flock/flock_control.hpp"

#include <string>

#include "drivers/common/command_io.hpp"
#include "drivers/flock/flock_decoder.hpp"

namespace handd::drivers::flock {
namespace {

using namespace std::chrono_literals;
constexpr auto kReplyTimeout = 500ms;

class FlockLink final : public DeviceLink {
public:
    FlockLink(const LinkConfig& config, TrackerEmitter& emitter)
        : config_(config)
        , emitter_(emitter) {}

    void begin(ByteStream& stream, LinkContext& ctx) override {
        reset(stream, ctx);
        sendText(stream, "B"); // point mode: ends a stream left running by a previous owner
        drainQuiet(stream, ctx, 50ms, 500ms);
        if (config_.fbb()) {
            // The flock ignores an auto-configuration that comes too close to another
            // command, and any command during one: the manual's pause, on both sides.
            ctx.sleepFor(config_.autoconfig_wait);
            sendBytes(stream, {'P', kParamAutoConfig, static_cast<std::uint8_t>(config_.units())});
            ctx.sleepFor(config_.autoconfig_wait);
            drainQuiet(stream, ctx, 20ms, 200ms);
            sendBytes(stream, {'P', kParamGroupMode, 1});
        }
        for (int r = 1; r <= config_.birds; ++r) {
            command(stream, config_.address(r), {formatCommand(config_.format)});
            command(stream, config_.address(r),
                    {'L', config_.hemisphere.axis, config_.hemisphere.sign});
        }
        sendText(stream, "F"); // run: a flock left asleep (G) measures nothing until then
        if (config_.fbb())
            checkSystemStatus(examine(stream, ctx, kParamSystemStatus));
        const int position_scaling = positionScaling(examine(stream, ctx, kParamPositionScaling));
        const std::uint8_t code = errorCode(examine(stream, ctx, kParamErrorCode));
        if (code != 0)
            ctx.deviceError("device error",
                            "Flock error code " + std::to_string(code) + " (O 10) at start-up");
        decoder_.emplace(DecoderConfig{config_.format, config_.fbb(),
                                       rangeInches(config_.ert, position_scaling)});
        sendText(stream, "@");
    }

    void consume(std::span<const std::uint8_t> bytes, std::int64_t host_ns,
                 LinkContext& ctx) override {
        const std::uint64_t resyncs_before = decoder_->resyncs();
        feedDecoder(*decoder_, bytes, [&](const Record& r) {
            // Standalone, the one bird is receiver 1; in group mode the trailing address
            // says whose record it is.
            const int receiver = config_.fbb() ? r.address - (config_.ert ? 1 : 0) : 1;
            if (!config_.reports(receiver))
                return;
            TrackerSample sample;
            sample.device_time_ns = host_ns;
            sample.position = r.position_m;
            sample.orientation = r.orientation;
            sample.sensor = receiver;
            emitter_.emit(sample, ctx);
        });
        ctx.health().addResyncs(decoder_->resyncs() - resyncs_before);
    }

    void end(ByteStream& stream) noexcept override {
        try {
            sendText(stream, "BG"); // point mode, then sleep: the transmitter off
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

    // A command to one unit: addressed on an FBB, plain for a standalone bird.
    void command(ByteStream& stream, int address, std::initializer_list<std::uint8_t> bytes) {
        Bytes out = config_.fbb() ? addressPrefix(address) : Bytes{};
        out.insert(out.end(), bytes);
        sendBytes(stream, out);
    }

    static Bytes examine(ByteStream& stream, LinkContext& ctx, std::uint8_t param) {
        sendBytes(stream, {'O', param});
        return readExact(stream, ctx, *examineReplyBytes(param), kReplyTimeout,
                         "O " + std::to_string(param));
    }

    // Replies that cannot be the flock's (another device's bytes, a stream still running)
    // fail the start-up as such, not as a scaling or a device error code.
    static int positionScaling(const Bytes& reply) {
        const int value = reply[0] | (reply[1] << 8);
        if (value != kScaling36 && value != kScaling72)
            throw DeviceError("bad reply", "reply to O 3 is " + hexBytes(reply) +
                                               " (position scaling 0 or 1 expected: 00 00 or "
                                               "01 00)");
        return value;
    }

    static std::uint8_t errorCode(const Bytes& reply) {
        if (reply[0] > kLastErrorCode)
            throw DeviceError("bad reply", "reply to O 10 is " + hexBytes(reply) +
                                               " (an error code 0.." +
                                               std::to_string(kLastErrorCode) + " expected)");
        return reply[0];
    }

    std::string unitName(int address) const {
        if (config_.ert && address == 1)
            return "the extended-range controller (FBB address 1)";
        return "bird " + std::to_string(address - (config_.ert ? 1 : 0)) + " (FBB address " +
               std::to_string(address) + ")";
    }

    // Every unit auto-configured must be accessible and running (after F), and every
    // reported bird must have a receiver.
    void checkSystemStatus(const Bytes& status) const {
        const auto fault = [&](int address, const std::string& what) {
            return DeviceError("configuration", unitName(address) + " " + what +
                                                    " (O 36: " + hexBytes(status) + ")");
        };
        for (int a = 1; a <= config_.units(); ++a) {
            const std::uint8_t s = status[static_cast<std::size_t>(a - 1)];
            if (!(s & kBirdAccessible))
                throw fault(a, "is not accessible");
            if (!(s & kBirdRunning))
                throw fault(a, "is not running after F (asleep, or its transmitter is off)");
        }
        for (int receiver : config_.reported) {
            const int a = config_.address(receiver);
            if (!(status[static_cast<std::size_t>(a - 1)] & kBirdReceiver))
                throw fault(a, "has no receiver");
        }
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
