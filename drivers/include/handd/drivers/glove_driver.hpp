// The glove driver interface: a device that produces timestamped raw channel samples.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <string>

namespace handd::drivers {

inline constexpr int kMaxGloveChannels = 24;

// One reading of every channel, in the glove's own raw units.
struct GloveSample {
    std::uint64_t seq = 0;           // 1, 2, ... per device; 0 means "no sample yet"
    std::int64_t device_time_ns = 0; // CLOCK_MONOTONIC when the reading was taken
    int channel_count = 0;
    std::array<double, kMaxGloveChannels> channels{};
};

// Called on the driver's own thread; must not block (it feeds latest-value slots).
using GloveSink = std::function<void(const GloveSample&)>;

class GloveDriver {
public:
    virtual ~GloveDriver() = default;
    virtual std::string spec() const = 0;   // as given on the command line
    virtual std::string layout() const = 0; // a model layout name (model::layoutName)
    virtual int channelCount() const = 0;
    // Starts the device thread; samples go to sink until stop().
    virtual void start(GloveSink sink) = 0;
    virtual void stop() = 0; // joins the thread; idempotent
};

} // namespace handd::drivers
