// The table from a device spec ("sim:demo", "cyberglove:/dev/ttyUSB0", "replay:FILE") to the
// driver that serves it.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "drivers/api/glove_driver.hpp"
#include "drivers/api/tracker_driver.hpp"
#include "model/hand.hpp"
#include "model/types.hpp"
#include "recording/input/input_recording.hpp"

namespace handd::app {

// A hand beyond the first: its own glove and tracker (a handle on a shared one).
struct HandDevice {
    std::unique_ptr<drivers::GloveDriver> glove;
    std::unique_ptr<drivers::TrackerDriver> tracker;
    std::optional<model::Side> glove_side; // as the glove knows it at opening
    // A two-hand sim scenario's hand (its own geometry: palm sensors where it needs them),
    // the model's hand when no hand file names one.
    std::optional<model::HandGeometry> sim_hand;
};

// Either live drivers (hand 0's, and those of any further hand), or one recording replayed in
// lockstep.
struct Devices {
    std::unique_ptr<drivers::GloveDriver> glove;
    std::unique_ptr<drivers::TrackerDriver> tracker;
    std::optional<recording::InputRecording> recording;
    std::string scenario; // a sim scenario whose built-in scene is the default; may be empty
    model::Side scenario_side = model::Side::Right; // the hand that plays it
    // The hand the glove says it is worn on (GloveDriver::handedness()) when it knows at
    // opening: the sim glove always does; a real glove (5DT USB PID, CyberGlove `?R`) only
    // once it has asked. The daemon takes the hand's side from here when the hand file says
    // nothing.
    std::optional<model::Side> glove_side;
    // Hands 1.. of the [[hand]] tables (openHands), or of a two-hand sim scenario; empty for
    // one hand.
    std::vector<HandDevice> more_hands;
    std::optional<model::HandGeometry> sim_hand; // hand 0's, as HandDevice::sim_hand
};

// Throws config::ConfigError naming the origin ("--glove", "FILE: glove") of a bad spec; a
// driver's spec error also names the spec and the key ("--glove: spec \"cyberglove:/dev/x?
// chanels=22\": unknown key \"chanels\" (keys: baud, channels, ...)"). Nothing is opened
// before a driver's start (a device not plugged in is not an error). `read_recording` false:
// a replay's specs are checked but its recording is not read (a reload's check).
Devices openDevices(const std::string& glove_spec, const std::string& glove_origin,
                    const std::string& tracker_spec, const std::string& tracker_origin,
                    bool read_recording = true);

// The serial port a spec opens, its PATH as given (cyberglove:PATH, 5dt:PATH, flock:PATH,
// fastrak:PATH); empty for a spec that opens none (sim, replay, the USB kinds, no known kind).
std::string serialPortOf(const std::string& spec);

// One tracker a spec names, alone (sim, a real driver; not replay): what openDevices opens
// for its tracker. Throws config::ConfigError naming the origin.
std::unique_ptr<drivers::TrackerDriver> openTracker(const std::string& spec,
                                                    const std::string& origin);

// One glove a spec names (sim, a real driver; not replay). Throws config::ConfigError naming
// the origin.
std::unique_ptr<drivers::GloveDriver> openGlove(const std::string& spec, const std::string& origin);

// A sim spec's scenario and side; nullopt for any other spec. Throws as openDevices does.
struct SimPlay {
    std::string scenario;
    model::Side side = model::Side::Right;
};
std::optional<SimPlay> simPlay(const std::string& spec, const std::string& origin);

// The side a glove reports, when it does.
std::optional<model::Side> sideOf(drivers::Handedness handedness);

// For --help and error messages.
inline constexpr const char* kSpecHelp =
    "sim, sim:SCENARIO[?glove_hz=H&tracker_hz=H&side=left|right], replay:FILE or a device "
    "(cyberglove:PATH, 5dt:PATH, 5dt-usb, flock:PATH, fastrak:PATH, liberty-usb, patriot-usb, "
    "trakstar-usb)";

// Every spec form with each driver's keys (drivers::describeKeys), for --help.
std::string deviceSpecHelp();

} // namespace handd::app
