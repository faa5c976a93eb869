// 5DT serial control: 'A' -> 0x55, 'G' -> 32-byte info, 'D' streams; the Glove 16 streams unasked.
#include "drivers/fivedt/fivedt_serial_control.hpp"

#include <string>

#include "drivers/common/command_io.hpp"
#include "drivers/fivedt/dg16_decoder.hpp"
#include "drivers/fivedt/dg5_decoder.hpp"

namespace handd::drivers::fivedt {
namespace {

using namespace std::chrono_literals;
constexpr std::uint8_t kInitReply = 0x55;
constexpr std::size_t kInfoBytes = 32;

class Glove5Link final : public DeviceLink {
public:
    Glove5Link(const SerialLinkConfig& config, GloveEmitter& emitter)
        : config_(config)
        , emitter_(emitter) {}

    void begin(ByteStream& stream, LinkContext& ctx) override {
        if (config_.wireless)
            return; // a wireless glove only streams
        drainQuiet(stream, ctx, 30ms, 300ms);
        sendText(stream, "A");
        // Bytes of a stream still running may come first: wait for the 0x55 itself.
        readUntil(stream, ctx, kInitReply, 64, 500ms, "A");
        sendText(stream, "G");
        const Bytes info = readExact(stream, ctx, kInfoBytes, 500ms, "G");
        if (info[0] != 66 || info[1] != 82)
            throw DeviceError("bad reply", "info packet does not start with 66 82: " +
                                               hexBytes(std::span(info).first(4)));
        emitter_.setHandedness(info[4] & 1 ? Handedness::Right : Handedness::Left);
        sendText(stream, "D");
    }

    void consume(std::span<const std::uint8_t> bytes, std::int64_t host_ns,
                 LinkContext& ctx) override {
        const std::uint64_t resyncs_before = decoder_.resyncs();
        feedDecoder(decoder_, bytes, [&](const Dg5Record& r) {
            // A wireless glove's tenth byte is its capability byte: bit 0 is the right hand.
            if (config_.wireless && r.tail)
                emitter_.setHandedness(*r.tail & 1 ? Handedness::Right : Handedness::Left);
            GloveSample sample;
            sample.device_time_ns = host_ns;
            sample.channel_count = 5;
            for (std::size_t i = 0; i < 5; ++i)
                sample.channels[i] = r.fingers[i];
            emitter_.emit(sample, ctx);
        });
        ctx.health().addResyncs(decoder_.resyncs() - resyncs_before);
    }

private:
    SerialLinkConfig config_;
    GloveEmitter& emitter_;
    Dg5Decoder decoder_;
};

class Glove16Link final : public DeviceLink {
public:
    explicit Glove16Link(GloveEmitter& emitter)
        : emitter_(emitter) {}

    // The Glove 16 streams without being asked (and the facts give it no commands).
    void begin(ByteStream&, LinkContext&) override {}

    void consume(std::span<const std::uint8_t> bytes, std::int64_t host_ns,
                 LinkContext& ctx) override {
        const std::uint64_t resyncs_before = decoder_.resyncs();
        feedDecoder(decoder_, bytes, [&](const Dg16Event& e) {
            if (e.kind == Dg16Event::Kind::Info) {
                emitter_.setHandedness(e.right ? Handedness::Right : Handedness::Left);
                return;
            }
            GloveSample sample;
            sample.device_time_ns = host_ns;
            sample.channel_count = kDg16Channels;
            for (std::size_t i = 0; i < kDg16Channels; ++i)
                sample.channels[i] = e.values[i];
            emitter_.emit(sample, ctx);
        });
        ctx.health().addResyncs(decoder_.resyncs() - resyncs_before);
    }

private:
    GloveEmitter& emitter_;
    Dg16Decoder decoder_;
};

} // namespace

std::unique_ptr<DeviceLink> makeSerialLink(const SerialLinkConfig& config, GloveEmitter& emitter) {
    if (config.model == SerialModel::Glove16)
        return std::make_unique<Glove16Link>(emitter);
    return std::make_unique<Glove5Link>(config, emitter);
}

} // namespace handd::drivers::fivedt
