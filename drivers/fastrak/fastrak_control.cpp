// Fastrak control: one output list for all four stations, so every record frames the same.
#include "drivers/fastrak/fastrak_control.hpp"

#include <algorithm>
#include <array>
#include <string>

#include "drivers/common/command_io.hpp"
#include "drivers/fastrak/fastrak_decoder.hpp"
#include "drivers/fastrak/fastrak_protocol.hpp"

namespace handd::drivers::fastrak {
namespace {

using namespace std::chrono_literals;

class FastrakLink final : public DeviceLink {
public:
    FastrakLink(const LinkConfig& config, TrackerEmitter& emitter)
        : config_(config)
        , emitter_(emitter)
        , decoder_({config.binary, outputItems(config.binary), false}) {}

    void begin(ByteStream& stream, LinkContext& ctx) override {
        sendText(stream, "c"); // continuous off: a running stream would bury the replies
        drainQuiet(stream, ctx, 50ms, 500ms);
        sendText(stream, "S");
        const Bytes status = readUntil(stream, ctx, '\n', 2 * kStatusRecordBytes, 1000ms, "S");
        if (status[0] != '2')
            throw DeviceError("bad reply",
                              "status record does not start with '2': " + hexBytes(status));
        sendText(stream, "U"); // inches
        // Every station, so that records of stations other than ours frame the same.
        std::string list;
        for (int item : outputItems(config_.binary))
            list += "," + std::to_string(item);
        for (int s = 1; s <= kMaxStations; ++s)
            sendText(stream, "O" + std::to_string(s) + list + "\r");
        sendText(stream, config_.binary ? "f" : "F");
        drainQuiet(stream, ctx, 30ms, 300ms); // none of these has a reply in the facts
        sendText(stream, "C");
    }

    void consume(std::span<const std::uint8_t> bytes, std::int64_t host_ns,
                 LinkContext& ctx) override {
        const std::uint64_t resyncs_before = decoder_.resyncs();
        feedDecoder(decoder_, bytes, [&](const Record& r) {
            // Every record carries its station digit: one stream serves several stations.
            if (std::find(config_.stations.begin(), config_.stations.end(), r.station) ==
                config_.stations.end())
                return;
            std::uint8_t& last = status_[static_cast<std::size_t>(r.station - 1)];
            if (r.status != last && r.status != ' ')
                ctx.deviceError("signal", std::string("station ") + std::to_string(r.station) +
                                              " reports status '" + static_cast<char>(r.status) +
                                              "'");
            last = r.status;
            TrackerSample sample;
            sample.device_time_ns = host_ns;
            sample.position = r.position_m;
            sample.orientation = r.orientation;
            sample.sensor = r.station;
            emitter_.emit(sample, ctx);
        });
        ctx.health().addResyncs(decoder_.resyncs() - resyncs_before);
    }

    void end(ByteStream& stream) noexcept override {
        try {
            sendText(stream, "c");
        } catch (...) {
        }
    }

private:
    LinkConfig config_;
    TrackerEmitter& emitter_;
    Decoder decoder_;
    std::array<std::uint8_t, kMaxStations> status_{' ', ' ', ' ', ' '}; // per station
};

} // namespace

std::vector<int> outputItems(bool binary) {
    return {kItemPosition, kItemQuaternion, binary ? kItemSpace : kItemCrLf};
}

std::unique_ptr<DeviceLink> makeLink(const LinkConfig& config, TrackerEmitter& emitter) {
    return std::make_unique<FastrakLink>(config, emitter);
}

} // namespace handd::drivers::fastrak
