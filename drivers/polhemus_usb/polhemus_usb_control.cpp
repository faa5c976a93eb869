// The Liberty / Patriot link: stop, configure, check the station map, stream continuously.
#include "drivers/polhemus_usb/polhemus_usb_control.hpp"

#include <algorithm>
#include <atomic>
#include <string>

#include "drivers/common/command_io.hpp"
#include "drivers/common/runner_drivers.hpp"
#include "drivers/polhemus_usb/polhemus_decoder.hpp"
#include "drivers/transport/usb_stream.hpp"

namespace handd::drivers::polhemus_usb {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

constexpr Product kLiberty[] = {
    {0xFF20, "Polhemus Liberty HS", 0x04, 0x88, true},
    {0xFF12, "Polhemus Liberty", 0x02, 0x82, false},
};
constexpr Product kPatriot[] = {
    {0xEF20, "Polhemus Patriot HS", 0x04, 0x88, true},
    {0xEF12, "Polhemus Patriot", 0x02, 0x82, false},
};

const Product& productOf(Model model, std::uint16_t pid) {
    for (const Product& p : products(model))
        if (p.pid == pid)
            return p;
    return products(model)[0];
}

DecoderConfig decoderConfig(Model model) {
    return DecoderConfig{model == Model::Liberty};
}

// The product the runner opened last, for the link made right after.
struct Opened {
    std::atomic<std::uint16_t> pid{0};
};

class PolhemusLink final : public DeviceLink {
public:
    PolhemusLink(const LinkConfig& config, const Product& product, TrackerEmitter& emitter)
        : config_(config)
        , product_(product)
        , emitter_(emitter)
        , decoder_(decoderConfig(config.model)) {}

    void begin(ByteStream& stream, LinkContext& ctx) override {
        // P ends a continuous stream left running (and sends one record, drained here).
        sendText(stream, "P");
        drainQuiet(stream, ctx, 50ms, 1000ms);
        sendText(stream, "F1\r"); // binary
        sendText(stream, "U1\r"); // centimetres
        const auto& h = config_.hemisphere;
        sendText(stream, "H*," + std::to_string(h[0]) + "," + std::to_string(h[1]) + "," +
                             std::to_string(h[2]) + "\r");
        sendText(stream, outputList(config_.model));
        if (product_.hs)
            sendText(stream, "@B0\r");
        checkStation(stream, ctx);
        sendText(stream, "C\r");
    }

    void consume(std::span<const std::uint8_t> bytes, std::int64_t host_ns,
                 LinkContext& ctx) override {
        const std::uint64_t resyncs_before = decoder_.resyncs();
        feedDecoder(decoder_, bytes, [&](const Record& r) {
            if (r.kind != Record::Kind::Pose)
                return; // a late reply to a start-up command
            if (r.device_error)
                ctx.deviceError("device error", "station " + std::to_string(r.station) +
                                                    " record with error byte " +
                                                    hexBytes(std::span(&r.error, 1)));
            if (std::find(config_.stations.begin(), config_.stations.end(), r.station) ==
                config_.stations.end())
                return;
            TrackerSample sample;
            sample.device_time_ns = host_ns;
            sample.position = r.position_m;
            sample.orientation = r.orientation;
            sample.sensor = r.station;
            if (r.stamp_ms)
                sample.device_stamp = *r.stamp_ms;
            emitter_.emit(sample, ctx);
        });
        ctx.health().addResyncs(decoder_.resyncs() - resyncs_before);
    }

    void end(ByteStream& stream) noexcept override {
        try {
            sendText(stream, "P");
        } catch (...) {
        }
    }

private:
    // ^U0: which stations have a sensor (detected) and which the device outputs (active).
    // Only a station in both streams (each reported one must be), so one detected but switched off
    // fails here, not as a silent stream. No reply is counted and the station assumed present.
    void checkStation(ByteStream& stream, LinkContext& ctx) {
        sendBytes(stream, {0x15, '0', '\r'});
        Decoder replies(decoderConfig(config_.model));
        std::uint8_t buffer[256];
        const auto deadline = Clock::now() + 1000ms;
        while (Clock::now() < deadline) {
            ctx.checkStop();
            const std::size_t n = stream.read(std::as_writable_bytes(std::span(buffer)), 20ms);
            replies.push(std::span(buffer, n));
            while (const auto r = replies.next()) {
                if (r->kind != Record::Kind::StationMap)
                    continue;
                for (int station : config_.stations)
                    if (!r->streams(station))
                        throw DeviceError("configuration", stationProblem(*r, station));
                return;
            }
        }
        std::string stations;
        for (int station : config_.stations)
            stations += (stations.empty() ? "" : ", ") + std::to_string(station);
        ctx.deviceError("no reply", "no station map in reply to ^U0 within 1000 ms; assuming "
                                    "station " +
                                        stations + (config_.stations.size() > 1 ? " are" : " is") +
                                        " active");
    }

    static std::string stationProblem(const Record& map, int number) {
        const auto bit = static_cast<unsigned>(1u << (number - 1));
        const std::string maps = " (^U0: detected " + hexWord(map.stations_detected) + ", active " +
                                 hexWord(map.stations_active) + ")";
        const std::string station = "station " + std::to_string(number);
        if (!(map.stations_detected & bit))
            return station + " is not active: no sensor detected on it" + maps;
        return station +
               " is not active: a sensor is detected but the station is switched "
               "off" +
               maps;
    }

    static std::string hexWord(std::uint16_t v) {
        static constexpr char kDigits[] = "0123456789abcdef";
        std::string s = "0x";
        for (int shift = 12; shift >= 0; shift -= 4)
            s += kDigits[(v >> shift) & 0xF];
        return s;
    }

    LinkConfig config_;
    const Product& product_;
    TrackerEmitter& emitter_;
    Decoder decoder_;
};

} // namespace

std::span<const Product> products(Model model) {
    if (model == Model::Liberty)
        return kLiberty;
    return kPatriot;
}

transport::UsbMatch usbMatch(Model model, std::string serial, std::string port) {
    transport::UsbMatch match;
    match.what = model == Model::Liberty ? "Polhemus Liberty" : "Polhemus Patriot";
    for (const Product& p : products(model))
        match.products.push_back({kVendor, p.pid, p.name});
    match.serial = std::move(serial);
    match.port = std::move(port);
    return match;
}

std::string outputList(Model model) {
    return model == Model::Liberty ? "O*,8,9,3,7\r" : "O*,2,7\r";
}

std::unique_ptr<TrackerDriver> makeTrackerOn(std::string spec, const LinkConfig& config,
                                             transport::UsbMatch match, transport::UsbOpener open) {
    auto opened = std::make_shared<Opened>();
    const Model model = config.model;
    return std::make_unique<RunnerTracker>(
        std::move(spec),
        [open = std::move(open), match, opened, model]() -> std::unique_ptr<ByteStream> {
            auto device = open(match);
            const Product& p = productOf(model, device->product().product);
            const auto available = device->endpoints();
            const auto out = transport::pickEndpoint(available, p.out);
            const auto in = transport::pickEndpoint(available, p.in);
            if (!out || !in)
                throw DeviceError("configuration",
                                  device->product().name + ": the interface has no bulk endpoints");
            opened->pid.store(p.pid);
            return std::make_unique<transport::UsbStream>(std::move(device), *out, *in);
        },
        [config, opened, model](TrackerEmitter& emitter) {
            return std::make_unique<PolhemusLink>(config, productOf(model, opened->pid.load()),
                                                  emitter);
        });
}

} // namespace handd::drivers::polhemus_usb
