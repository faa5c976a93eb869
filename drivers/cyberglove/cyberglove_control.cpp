// CyberGlove control: binary queries and sets with fixed-length replies, then stream or poll.
#include "drivers/cyberglove/cyberglove_control.hpp"

#include <string>

#include "drivers/common/command_io.hpp"
#include "drivers/common/frame_buffer.hpp"

namespace handd::drivers::cyberglove {
namespace {

using namespace std::chrono_literals;
constexpr auto kReplyTimeout = 500ms;
constexpr auto kPollTimeout = 100ms;    // a poll reply later than this is asked for again
constexpr std::uint8_t kGloveReady = 3; // ?G: connected and initialised

class CyberLink final : public DeviceLink {
public:
    CyberLink(const LinkConfig& config, GloveEmitter& emitter)
        : config_(config)
        , emitter_(emitter)
        , decoder_({config.channels, config.timestamp, config.status}) {}

    void begin(ByteStream& stream, LinkContext& ctx) override {
        awaiting_ = false;
        next_poll_ = {}; // the first poll goes at once
        stopStream(stream);
        drainQuiet(stream, ctx, 30ms, 500ms);
        const std::uint8_t ready = query(stream, ctx, 'G', 1)[0];
        if (ready != kGloveReady)
            throw DeviceError("not ready", "glove not connected or not initialised (?G = " +
                                               std::to_string(ready) + ", expected 3)");
        sensors_ = query(stream, ctx, 'S', 1)[0];
        if (const auto problem = sensorCountProblem(sensors_, config_.channels))
            throw DeviceError("sensor count", *problem);
        // Asked for, not relied on: Shadow Robot's driver, which ran on CyberGlove I and II,
        // never sends N and reads 24 values a record; records are framed by their
        // terminator, so whatever count the glove sends is read.
        trySet(stream, ctx, 'N', static_cast<std::uint8_t>(config_.channels));
        set(stream, ctx, 'M', {0xFF, 0xFF, 0xFF}); // every sensor in the software mask
        set(stream, ctx, 'D', {static_cast<std::uint8_t>(config_.timestamp)});
        set(stream, ctx, 'U', {static_cast<std::uint8_t>(config_.status)});
        const std::uint8_t right = query(stream, ctx, 'R', 1)[0];
        emitter_.setHandedness(right ? Handedness::Right : Handedness::Left);
        query(stream, ctx, 'P', 3); // parameter flags: read so a dead link fails here
        if (config_.poll)
            return;
        // The ASCII form: the byte order of the binary 'T' words is not in the facts. Its
        // reply's format is not either, so it is drained.
        const PeriodWords words = periodWords(config_.rate_hz);
        sendText(stream, "t " + std::to_string(words.w1) + " " + std::to_string(words.w2) + "\r");
        drainQuiet(stream, ctx, 30ms, 300ms);
        sendText(stream, "S");
    }

    void beforeRead(ByteStream& stream, LinkContext& ctx) override {
        if (!config_.poll)
            return;
        if (awaiting_ && std::chrono::steady_clock::now() - asked_at_ < kPollTimeout)
            return;
        // Polls keep to the rate, so that a fast glove does not flood the port: each G has
        // its slot on a fixed schedule of 1/rate steps and none goes before it. The wait is
        // rounded up, so a poll is late by under a millisecond, never early, and the next
        // slot stays where it was: the polls neither run ahead of the rate nor drift behind.
        const auto now = std::chrono::steady_clock::now();
        if (!awaiting_ && now < next_poll_)
            ctx.sleepFor(std::chrono::ceil<std::chrono::milliseconds>(next_poll_ - now));
        sendText(stream, "G");
        awaiting_ = true;
        asked_at_ = std::chrono::steady_clock::now();
        // A poll a whole period or more behind its slot (a late reply, a resend) restarts
        // the schedule from itself: missed slots are not made up for with a burst of polls.
        const auto period = std::chrono::nanoseconds(1'000'000'000 / config_.rate_hz);
        if (next_poll_ + period <= asked_at_)
            next_poll_ = asked_at_ + period;
        else
            next_poll_ += period;
    }

    void consume(std::span<const std::uint8_t> bytes, std::int64_t host_ns,
                 LinkContext& ctx) override {
        const std::uint64_t resyncs_before = decoder_.resyncs();
        feedDecoder(decoder_, bytes, [&](const Event& event) { handle(event, host_ns, ctx); });
        ctx.health().addResyncs(decoder_.resyncs() - resyncs_before);
    }

    void end(ByteStream& stream) noexcept override {
        try {
            stopStream(stream);
        } catch (...) {
        }
    }

private:
    // Both stop forms the sources name: 0x03, and the characters '^' 'c'.
    static void stopStream(ByteStream& stream) {
        sendBytes(stream, {0x03});
        sendText(stream, "^c");
    }

    void handle(const Event& event, std::int64_t host_ns, LinkContext& ctx) {
        awaiting_ = false;
        if (event.kind == Event::Kind::Error) {
            if (event.unplugged)
                ctx.deviceError("glove unplugged", "glove unplugged from its interface (e g)");
            if (event.sample_error)
                ctx.deviceError("sample error", "glove reported a sample error (e s)");
            return;
        }
        const Record& r = event.record;
        if (values_ == 0)
            ctx.noteForStreaming(countNote(r.count));
        values_ = r.count;
        GloveSample sample;
        sample.device_time_ns = host_ns;
        // The layout's sensors are the first values; any after them are not its own.
        sample.channel_count = config_.channels;
        for (int i = 0; i < config_.channels; ++i)
            sample.channels[static_cast<std::size_t>(i)] = r.values[static_cast<std::size_t>(i)];
        if (r.stamp)
            sample.device_stamp = stamps_.unwrap(*r.stamp);
        emitter_.emit(sample, ctx);
    }

    std::string countNote(int count) const {
        std::string note = std::to_string(count) +
                           " values a record (?S = " + std::to_string(sensors_) + " sensors, N " +
                           std::to_string(config_.channels) + " " + n_reply_ + ")";
        if (count > config_.channels)
            note += ": the first " + std::to_string(config_.channels) +
                    " are the layout's, the other " + std::to_string(count - config_.channels) +
                    " ignored";
        return note;
    }

    // letter value -> letter 0, where the glove may not answer as the others do: a reply
    // that does not come or differs is drained and said in the Streaming message.
    void trySet(ByteStream& stream, LinkContext& ctx, char letter, std::uint8_t value) {
        sendBytes(stream, {static_cast<std::uint8_t>(letter), value});
        try {
            const Bytes reply = readExact(stream, ctx, 2, kReplyTimeout, std::string(1, letter));
            if (reply[0] == static_cast<std::uint8_t>(letter) && reply[1] == 0) {
                n_reply_ = "acknowledged";
                return;
            }
            n_reply_ = "answered " + hexBytes(reply);
        } catch (const DeviceError& e) {
            if (e.kind() != "no reply")
                throw;
            n_reply_ = "not answered";
        }
        drainQuiet(stream, ctx, 30ms, 300ms);
    }

    // "?" letter -> "?" letter value(s) 0.
    static Bytes query(ByteStream& stream, LinkContext& ctx, char letter, std::size_t n) {
        sendBytes(stream, {'?', static_cast<std::uint8_t>(letter)});
        const std::string what = std::string("?") + letter;
        Bytes reply = readExact(stream, ctx, n + 3, kReplyTimeout, what);
        if (reply[0] != '?' || reply[1] != static_cast<std::uint8_t>(letter) || reply.back() != 0)
            throw DeviceError("bad reply", "reply to " + what + " is " + hexBytes(reply));
        return Bytes(reply.begin() + 2, reply.end() - 1);
    }

    // letter value(s) -> letter 0.
    static void set(ByteStream& stream, LinkContext& ctx, char letter,
                    std::initializer_list<std::uint8_t> values) {
        Bytes command{static_cast<std::uint8_t>(letter)};
        command.insert(command.end(), values);
        sendBytes(stream, command);
        const Bytes reply = readExact(stream, ctx, 2, kReplyTimeout, std::string(1, letter));
        if (reply[0] != static_cast<std::uint8_t>(letter) || reply[1] != 0)
            throw DeviceError("bad reply",
                              "reply to " + std::string(1, letter) + " is " + hexBytes(reply));
    }

    LinkConfig config_;
    GloveEmitter& emitter_;
    Decoder decoder_;
    int sensors_ = 0;              // ?S
    int values_ = 0;               // values in the last record; 0 before the first
    std::string n_reply_ = "sent"; // what became of N
    StampUnwrapper stamps_;
    bool awaiting_ = false;
    std::chrono::steady_clock::time_point asked_at_{};
    std::chrono::steady_clock::time_point next_poll_{}; // the next poll's slot
};

} // namespace

std::optional<std::string> sensorCountProblem(int reported, int channels) {
    const std::string have = "the glove has " + std::to_string(reported) + " sensors";
    if (reported < 1 || reported > kMaxValues)
        return "?S reports " + std::to_string(reported) + " sensors (1.." +
               std::to_string(kMaxValues) + " expected)";
    if (reported < channels)
        return have + " but the spec says channels=" + std::to_string(channels);
    // Both layouts are known and the 18-sensor order is not the first 18 of the 22.
    if ((reported == 18 || reported == 22) && reported != channels)
        return have + " but the spec says channels=" + std::to_string(channels) +
               " (layout cyberglove" + std::to_string(reported) +
               " wants channels=" + std::to_string(reported) + ")";
    return std::nullopt;
}

PeriodWords periodWords(int rate_hz) {
    const int rate = std::clamp(rate_hz, 2, 150);
    return {static_cast<int>((115200 + rate / 2) / rate), 1};
}

std::unique_ptr<DeviceLink> makeLink(const LinkConfig& config, GloveEmitter& emitter) {
    return std::make_unique<CyberLink>(config, emitter);
}

} // namespace handd::drivers::cyberglove
