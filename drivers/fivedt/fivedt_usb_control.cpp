// The Ultra's link: the glove the PID says, checked against the layout; one reading a report.
#include "drivers/fivedt/fivedt_usb_control.hpp"

#include <atomic>

#include "drivers/fivedt/ultra_decoder.hpp"
#include "drivers/transport/hid_stream.hpp"

namespace handd::drivers::fivedt {
namespace {

// The PID of the glove the runner opened last, for the link made right after the open (on
// the same thread; atomic for the status readers).
struct Opened {
    std::atomic<std::uint16_t> pid{0};
};

class UltraLink final : public DeviceLink {
public:
    UltraLink(int sensors, std::uint16_t pid, GloveEmitter& emitter)
        : sensors_(sensors)
        , pid_(pid)
        , emitter_(emitter)
        , decoder_(sensors) {}

    // The Ultra streams reports unasked; start-up checks that the glove fits the layout.
    void begin(ByteStream&, LinkContext&) override {
        const auto product = ultraProduct(pid_);
        if (!product)
            throw DeviceError("configuration",
                              "PID " + std::to_string(pid_) + " is no Data Glove Ultra");
        // A 14-sensor glove serves the 5-channel layout with its near joints; a 5-sensor
        // glove cannot fill 14 channels.
        if (product->sensors < sensors_)
            throw DeviceError("configuration", ultraName(pid_) +
                                                   " has 5 sensors: the layout 5dt14 needs 14 "
                                                   "(say sensors=5)");
        emitter_.setHandedness(product->left ? Handedness::Left : Handedness::Right);
    }

    void consume(std::span<const std::uint8_t> report, std::int64_t host_ns,
                 LinkContext& ctx) override {
        const std::uint64_t resyncs_before = decoder_.resyncs();
        if (const auto r = decoder_.decode(report)) {
            GloveSample sample;
            sample.device_time_ns = host_ns;
            sample.channel_count = r->count;
            for (std::size_t i = 0; i < static_cast<std::size_t>(r->count); ++i)
                sample.channels[i] = r->values[i];
            emitter_.emit(sample, ctx);
        }
        ctx.health().addResyncs(decoder_.resyncs() - resyncs_before);
    }

private:
    int sensors_;
    std::uint16_t pid_;
    GloveEmitter& emitter_;
    UltraDecoder decoder_;
};

std::vector<transport::UsbProduct> ultraProducts() {
    std::vector<transport::UsbProduct> out;
    for (std::uint16_t pid = 0; pid <= kUltraLastProduct; ++pid)
        out.push_back({kUltraVendor, pid, ultraName(pid)});
    return out;
}

} // namespace

const transport::HidMatch& ultraIds() {
    static const transport::HidMatch ids{"5DT Data Glove Ultra", ultraProducts(), ""};
    return ids;
}

std::unique_ptr<GloveDriver> makeUltraGlove(std::string spec, const std::string& sensors_key,
                                            std::string serial, transport::HidOpener open,
                                            const transport::HidProbe& probe) {
    transport::HidMatch match = ultraIds();
    match.serial = std::move(serial);
    int sensors = 14;
    if (sensors_key == "5")
        sensors = 5;
    else if (sensors_key == "auto")
        if (const auto pid = probe(match))
            if (const auto product = ultraProduct(*pid))
                sensors = product->sensors;
    GloveInfo info{std::move(spec), sensors == 5 ? "5dt5" : "5dt14", sensors};
    auto opened = std::make_shared<Opened>();
    return std::make_unique<RunnerGlove>(
        std::move(info),
        [open = std::move(open), match, opened]() -> std::unique_ptr<ByteStream> {
            auto device = open(match);
            opened->pid.store(device->product().product);
            return std::make_unique<transport::HidStream>(std::move(device));
        },
        [sensors, opened](GloveEmitter& emitter) {
            return std::make_unique<UltraLink>(sensors, opened->pid.load(), emitter);
        });
}

} // namespace handd::drivers::fivedt
