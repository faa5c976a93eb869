// The interface every emulated device implements, and the output it fills.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "tools/handd_fake/motion.hpp"

namespace handd::fake {

// What a device sends, and one expected-output line per record (for capture files).
struct Emission {
    std::vector<std::uint8_t> bytes;
    std::vector<std::string> truth;

    void add(std::span<const std::uint8_t> b) { bytes.insert(bytes.end(), b.begin(), b.end()); }
    void add(std::initializer_list<std::uint8_t> b) { bytes.insert(bytes.end(), b); }
    void addText(std::string_view s) { bytes.insert(bytes.end(), s.begin(), s.end()); }
};

// Host bytes sent after a pause (seconds) since the step before.
struct CommandStep {
    double pause_s = 0.0;
    std::vector<std::uint8_t> bytes;
};

class EmulatedDevice {
public:
    virtual ~EmulatedDevice() = default;
    virtual std::string_view name() const = 0;
    // Bytes from the host at time t (seconds): commands, answered into out.
    virtual void input(std::span<const std::uint8_t> bytes, double t, Emission& out) = 0;
    // The records due by t, whole, appended to out; nothing when the device is not streaming.
    virtual void tick(double t, Emission& out) = 0;
    // Back to the power-on state: a replugged device has forgotten its configuration.
    virtual void powerOn() = 0;
    // The host bytes that make the device stream as its driver configures it (for captures).
    virtual std::vector<std::uint8_t> streamCommands() const = 0;
    // The same bytes in the steps a driver must pause between (a Flock's auto-configuration).
    virtual std::vector<CommandStep> streamSteps() const { return {{0.0, streamCommands()}}; }
    // A control line's words after the device name ("set 3 200"); false with a reason when
    // the device does not understand them.
    virtual bool control(const std::vector<std::string>& words, std::string& error) = 0;
    // The capture header's "config:" line: how the decoder must be set up for its records.
    virtual std::string captureConfig() const = 0;
    // The record period while streaming, in seconds.
    virtual double period() const = 0;
};

// What every device is built from.
struct DeviceOptions {
    const Motion* motion = nullptr;
    double rate_hz = 0.0; // 0: the device's own rate
    bool left = false;    // gloves: report a left hand
};

struct CyberGloveOptions {
    int sensors = 22;
    std::string name = "cyberglove"; // several gloves: cyberglove, cyberglove2, ...
};
std::unique_ptr<EmulatedDevice> makeCyberGlove(const DeviceOptions& base, CyberGloveOptions o);

struct FiveDtOptions {
    int model = 5;          // 5 or 16
    bool ten_bytes = false; // Data Glove 5: records with a tenth byte 0x55
};
std::unique_ptr<EmulatedDevice> makeFiveDt(const DeviceOptions& base, FiveDtOptions o);

struct FlockOptions {
    int birds = 1;                     // receivers
    bool ert = false;                  // an extended-range controller is FBB unit 1; scaling 144 in
    bool asleep = false;               // at power-on: nothing measured until F
    std::string format = "quaternion"; // for streamCommands: "quaternion" or "angles"
};
std::unique_ptr<EmulatedDevice> makeFlock(const DeviceOptions& base, FlockOptions o);

struct FastrakOptions {
    int stations = 1;
    bool binary = true; // for streamCommands
};
std::unique_ptr<EmulatedDevice> makeFastrak(const DeviceOptions& base, FastrakOptions o);

// Parses "set CH VALUE" for gloves: raw value overrides, kept until "release CH".
bool parseIndexValue(const std::vector<std::string>& words, int& index, long& value);

} // namespace handd::fake
