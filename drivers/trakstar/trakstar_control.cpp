// The trakSTAR link: P 50 1 and 600 ms, O 3, each sensor's format and hemisphere, then polls.
#include "drivers/trakstar/trakstar_control.hpp"

#include <string>
#include <vector>

#include "drivers/common/command_io.hpp"
#include "drivers/common/runner_drivers.hpp"
#include "drivers/transport/usb_stream.hpp"

namespace handd::drivers::trakstar {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
constexpr std::uint8_t kParamPositionScaling = 3;
constexpr std::uint8_t kParamAutoConfig = 50;
constexpr auto kAutoConfigWait = 600ms;
constexpr auto kReplyTimeout = 500ms;
// A B whose reply has not come by then is asked again (the runner's silence limit decides
// when the device is gone).
constexpr auto kPollRetry = 100ms;
constexpr auto kSilentRest = 1000ms;

class TrakstarLink final : public DeviceLink {
public:
    TrakstarLink(const LinkConfig& config, TrackerEmitter& emitter)
        : config_(config)
        , emitter_(emitter) {}

    void begin(ByteStream& stream, LinkContext& ctx) override {
        sendBytes(stream, {'P', kParamAutoConfig, 1});
        ctx.sleepFor(kAutoConfigWait);
        drainQuiet(stream, ctx, 20ms, 200ms);
        sendBytes(stream, {'O', kParamPositionScaling});
        const Bytes scaling = readExact(stream, ctx, 2, kReplyTimeout, "O 3");
        const int position_scaling = scaling[0] | (scaling[1] << 8);
        for (int sensor : config_.sensors) {
            command(stream, sensor, {formatCommand(config_.format)});
            command(stream, sensor, {'L', config_.hemisphere.axis, config_.hemisphere.sign});
        }
        decoder_.emplace(
            DecoderConfig{config_.format, ascension::rangeInches(false, position_scaling)});
    }

    void beforeRead(ByteStream& stream, LinkContext& ctx) override {
        const auto now = Clock::now();
        if (outstanding_ ? now - sent_ < kPollRetry : now - sent_ < config_.poll_interval)
            return;
        // Point mode answers one sensor a B: several are asked in turn. One that does not
        // answer within the retry time (nothing plugged in) rests for a while, so that the
        // others keep their rate and the link is not silent long enough to count as lost.
        if (outstanding_) {
            resting_until_[next_] = now + kSilentRest;
            advance(now);
        }
        // One B, one record: without phasing bits, bytes still waiting are no part of the
        // next reply, and dropping them keeps records aligned after a short or late reply.
        const std::uint64_t resyncs_before = decoder_->resyncs();
        decoder_->dropPending();
        ctx.health().addResyncs(decoder_->resyncs() - resyncs_before);
        asked_ = config_.sensors[next_];
        command(stream, asked_, {'B'});
        outstanding_ = true;
        sent_ = now;
    }

    void consume(std::span<const std::uint8_t> bytes, std::int64_t host_ns,
                 LinkContext& ctx) override {
        const std::uint64_t resyncs_before = decoder_->resyncs();
        feedDecoder(*decoder_, bytes, [&](const Record& r) {
            if (outstanding_) {
                resting_until_[next_] = {}; // it answers: a silence was a glitch
                advance(Clock::now());
            }
            outstanding_ = false;
            if (!r.phased && !said_unphased_) {
                said_unphased_ = true;
                ctx.noteForStreaming("its records carry no phasing bit: framed by their "
                                     "length (" +
                                     std::to_string(decoder_->recordSize()) + " bytes a reply)");
            }
            TrackerSample sample;
            sample.device_time_ns = host_ns;
            sample.position = r.position_m;
            sample.orientation = r.orientation;
            sample.sensor = asked_;
            emitter_.emit(sample, ctx);
        });
        ctx.health().addResyncs(decoder_->resyncs() - resyncs_before);
    }

private:
    // The next sensor not resting (the next one when all are).
    void advance(Clock::time_point now) {
        const std::size_t n = config_.sensors.size();
        for (std::size_t i = 1; i <= n; ++i) {
            const std::size_t candidate = (next_ + i) % n;
            if (resting_until_[candidate] <= now) {
                next_ = candidate;
                return;
            }
        }
        next_ = (next_ + 1) % n;
    }

    static void command(ByteStream& stream, int sensor, std::initializer_list<std::uint8_t> bytes) {
        Bytes out = ascension::addressPrefix(sensor);
        out.insert(out.end(), bytes);
        sendBytes(stream, out);
    }

    LinkConfig config_;
    TrackerEmitter& emitter_;
    std::optional<Decoder> decoder_;
    bool outstanding_ = false;
    std::size_t next_ = 0; // the index in sensors of the next sensor to ask
    int asked_ = 0;        // the sensor the outstanding B asked
    std::vector<Clock::time_point> resting_until_ = std::vector<Clock::time_point>(
        config_.sensors.size()); // a sensor that did not answer is not asked before then
    bool said_unphased_ = false;
    Clock::time_point sent_{};
};

} // namespace

const std::vector<transport::UsbProduct>& productTable() {
    static const std::vector<transport::UsbProduct> table{
        {0x21E2, 0x1005, "Ascension trakSTAR"},  {0x21E2, 0x1003, "Ascension medSAFE"},
        {0x21E2, 0x1008, "Ascension driveBAY2"}, {0x04B4, 0x1005, "Ascension trakSTAR"},
        {0x04B4, 0x1003, "Ascension medSAFE"},   {0x04B4, 0x1008, "Ascension driveBAY2"},
    };
    return table;
}

transport::UsbMatch usbMatch(std::string serial, std::string port) {
    transport::UsbMatch match;
    match.what = "Ascension trakSTAR/medSAFE/driveBAY";
    match.products = productTable();
    match.serial = std::move(serial);
    match.port = std::move(port);
    match.configuration = 1;
    match.interface = 0;
    return match;
}

std::unique_ptr<TrackerDriver> makeTrackerOn(std::string spec, const LinkConfig& config,
                                             transport::UsbMatch match, transport::UsbOpener open) {
    return std::make_unique<RunnerTracker>(
        std::move(spec),
        [open = std::move(open), match]() -> std::unique_ptr<ByteStream> {
            auto device = open(match);
            const auto available = device->endpoints();
            const auto out = transport::pickEndpoint(available, kOutEndpoint);
            const auto in = transport::pickEndpoint(available, kInEndpoint);
            if (!out || !in)
                throw DeviceError("configuration",
                                  device->product().name + ": the interface has no bulk endpoints");
            // A program that stopped mid-transfer can leave the IN endpoint halted, and then
            // no reply ever comes; PointATC3DG clears it at every open as well.
            device->clearHalt(*in);
            return std::make_unique<transport::UsbStream>(std::move(device), *out, *in);
        },
        [config](TrackerEmitter& emitter) {
            return std::make_unique<TrakstarLink>(config, emitter);
        });
}

} // namespace handd::drivers::trakstar
