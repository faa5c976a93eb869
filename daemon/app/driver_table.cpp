// The table from a device spec ("sim:demo", "cyberglove:/dev/ttyUSB0", "replay:FILE") to the
// driver that serves it.
#include "daemon/app/driver_table.hpp"

#include <functional>
#include <stdexcept>
#include <vector>

#include "config/config_error.hpp"
#include "daemon/sim/scenario.hpp"
#include "daemon/sim/sim_devices.hpp"
#include "drivers/common/spec.hpp"
#include "drivers/cyberglove/cyberglove.hpp"
#include "drivers/fastrak/fastrak.hpp"
#include "drivers/fivedt/fivedt_serial.hpp"
#include "drivers/fivedt/fivedt_usb.hpp"
#include "drivers/flock/flock.hpp"
#include "drivers/polhemus_usb/polhemus_usb.hpp"
#include "drivers/trakstar/trakstar.hpp"

namespace handd::app {
namespace {

// Enough of a spec to choose its row (the row's driver parses the whole text).
struct Spec {
    std::string text; // as given, for messages
    std::string kind; // before the first ':' or '?' ("5dt-usb?serial=S" has no path)
    std::string arg;  // after it, up to a '?'; empty when absent
};

Spec split(const std::string& spec) {
    const std::string base = spec.substr(0, spec.find('?'));
    const auto colon = base.find(':');
    if (colon == std::string::npos)
        return {spec, base, ""};
    return {spec, base.substr(0, colon), base.substr(colon + 1)};
}

std::string scenarioList() {
    std::string out;
    for (auto name : sim::scenarioNames())
        out += (out.empty() ? "" : ", ") + std::string(name);
    return out;
}

using MakeGlove = std::unique_ptr<drivers::GloveDriver> (*)(std::string_view);
using MakeTracker = std::unique_ptr<drivers::TrackerDriver> (*)(std::string_view);
using Keys = std::span<const drivers::SpecKey> (*)();

// A real driver's factory, its spec errors turned into configuration errors (exit 2) that
// name the flag or file key, the spec and the key at fault.
template <class Make> auto real(Make make) {
    return [make](const Spec& s, const std::string& origin) {
        try {
            return make(s.text);
        } catch (const drivers::SpecError& e) {
            throw config::ConfigError(origin + ": " + e.what());
        }
    };
}

// A sim spec's keys. Both rates are accepted in either spec, so that the same string can be
// given to --glove and --tracker; each device takes its own.
std::span<const drivers::SpecKey> simSpecKeys() {
    static const std::vector<drivers::SpecKey> keys{
        drivers::numberKey("glove_hz", 1, 2000, sim::SimOptions{}.glove_hz, "glove rate in Hz"),
        drivers::numberKey("tracker_hz", 1, 2000, sim::SimOptions{}.tracker_hz,
                           "tracker rate in Hz"),
        drivers::choiceKey("side", {"right", "left"}, "right", "the hand that plays it"),
    };
    return keys;
}

sim::SimOptions simOptions(const Spec& spec, const std::string& origin) {
    drivers::ParsedSpec parsed;
    try {
        parsed = drivers::parseSpec(spec.text, "sim", simSpecKeys(), drivers::SpecPath::Optional);
    } catch (const drivers::SpecError& e) {
        throw config::ConfigError(origin + ": " + e.what());
    }
    sim::SimOptions options;
    if (!parsed.path.empty())
        options.scenario = parsed.path;
    if (!sim::makeScenario(options.scenario))
        throw config::ConfigError(origin + ": expected a scenario name after sim: (one of " +
                                  scenarioList() + "), got \"" + options.scenario + "\"");
    options.glove_hz = parsed.number("glove_hz");
    options.tracker_hz = parsed.number("tracker_hz");
    options.side = parsed.choice("side") == "left" ? model::Side::Left : model::Side::Right;
    return options;
}

// One row per driver kind. A real device adds a row here; the runtime never names drivers.
// A row without a glove (tracker) factory refuses that role.
struct Row {
    const char* kind;
    const char* form; // as README.md and --help document it
    const char* what;
    Keys keys; // nullptr: no driver keys
    std::function<std::unique_ptr<drivers::GloveDriver>(const Spec&, const std::string&)> glove;
    std::function<std::unique_ptr<drivers::TrackerDriver>(const Spec&, const std::string&)> tracker;
    bool serial = false; // the spec's path is a serial port (serialPortOf)
};

const std::vector<Row>& table() {
    static const std::vector<Row> rows{
        {"sim", "sim, sim:SCENARIO?glove_hz=100&tracker_hz=120&side=right",
         "simulated glove and tracker playing a scenario", &simSpecKeys,
         [](const Spec& s, const std::string& origin) {
             return sim::makeGlove(simOptions(s, origin));
         },
         [](const Spec& s, const std::string& origin) {
             return sim::makeTracker(simOptions(s, origin));
         }},
        {"cyberglove", "cyberglove:/dev/ttyUSB0?baud=115200&channels=22",
         "glove: CyberGlove I/II, serial", &drivers::cyberglove::specKeys,
         real(MakeGlove{&drivers::cyberglove::makeGlove}), nullptr, true},
        {"5dt", "5dt:/dev/ttyUSB0?model=5|16", "glove: 5DT Data Glove 5 / 16, serial",
         &drivers::fivedt::serialSpecKeys, real(MakeGlove{&drivers::fivedt::makeSerialGlove}),
         nullptr, true},
        {"flock", "flock:/dev/ttyUSB1?baud=115200&birds=1&bird=1&hemisphere=forward&ert=0",
         "tracker: Ascension Flock of Birds, serial", &drivers::flock::specKeys, nullptr,
         real(MakeTracker{&drivers::flock::makeTracker}), true},
        {"fastrak", "fastrak:/dev/ttyS0?baud=9600&station=1", "tracker: Polhemus Fastrak, serial",
         &drivers::fastrak::specKeys, nullptr, real(MakeTracker{&drivers::fastrak::makeTracker}),
         true},
        {"5dt-usb", "5dt-usb[?serial=S]", "glove: 5DT Data Glove Ultra, USB HID",
         &drivers::fivedt::usbSpecKeys, real(MakeGlove{&drivers::fivedt::makeUsbGlove}), nullptr},
        {"liberty-usb", "liberty-usb?station=1", "tracker: Polhemus Liberty, USB",
         &drivers::polhemus_usb::libertySpecKeys, nullptr,
         real(MakeTracker{&drivers::polhemus_usb::makeLibertyTracker})},
        {"patriot-usb", "patriot-usb?station=1", "tracker: Polhemus Patriot, USB",
         &drivers::polhemus_usb::patriotSpecKeys, nullptr,
         real(MakeTracker{&drivers::polhemus_usb::makePatriotTracker})},
        {"trakstar-usb", "trakstar-usb?sensor=1",
         "tracker: Ascension trakSTAR / medSAFE / driveBAY, USB", &drivers::trakstar::specKeys,
         nullptr, real(MakeTracker{&drivers::trakstar::makeTracker})},
    };
    return rows;
}

std::string kindsFor(bool glove) {
    std::string out;
    for (const Row& row : table())
        if (glove ? bool(row.glove) : bool(row.tracker))
            out += (out.empty() ? "" : ", ") + std::string(row.kind);
    return out + ", replay";
}

// Opens the glove (or tracker) a spec names through its row; throws naming the origin.
template <class Driver, class Factory>
std::unique_ptr<Driver> open(const Spec& spec, const std::string& origin, bool glove,
                             Factory Row::*factory) {
    for (const Row& row : table()) {
        if (spec.kind != row.kind)
            continue;
        if (!(row.*factory))
            throw config::ConfigError(
                origin + ": " + spec.kind + " is " + (glove ? "a tracker" : "a glove") +
                ", not a " + (glove ? "glove" : "tracker") + " (" + (glove ? "glove" : "tracker") +
                " kinds: " + kindsFor(glove) + ")");
        return (row.*factory)(spec, origin);
    }
    throw config::ConfigError(origin + ": expected a " + (glove ? "glove" : "tracker") + " spec (" +
                              kindsFor(glove) + "; handd --help lists the forms), got \"" +
                              spec.text + "\"");
}

} // namespace

std::string deviceSpecHelp() {
    std::string out = "Device specs (--glove, --tracker; config keys glove, tracker):\n"
                      "  replay:FILE\n      both devices from an input recording (the same FILE "
                      "for both)\n";
    for (const Row& row : table()) {
        out += "  " + std::string(row.form) + "\n      " + row.what + "\n";
        if (!row.keys)
            continue;
        // The text must outlive the views into it.
        const std::string keys = drivers::describeKeys(row.keys());
        for (std::string_view rest = keys; !rest.empty();) {
            const auto nl = rest.find('\n');
            out += "    " + std::string(rest.substr(0, nl)) + "\n";
            rest = nl == std::string_view::npos ? "" : rest.substr(nl + 1);
        }
    }
    return out;
}

std::string serialPortOf(const std::string& spec) {
    const Spec s = split(spec);
    for (const Row& row : table())
        if (row.kind == s.kind)
            return row.serial ? s.arg : std::string();
    return {};
}

std::unique_ptr<drivers::GloveDriver> openGlove(const std::string& spec,
                                                const std::string& origin) {
    return open<drivers::GloveDriver>(split(spec), origin, true, &Row::glove);
}

std::optional<SimPlay> simPlay(const std::string& spec, const std::string& origin) {
    const Spec s = split(spec);
    if (s.kind != "sim")
        return std::nullopt;
    const sim::SimOptions o = simOptions(s, origin);
    return SimPlay{o.scenario, o.side};
}

std::optional<model::Side> sideOf(drivers::Handedness handedness) {
    switch (handedness) {
    case drivers::Handedness::Left:
        return model::Side::Left;
    case drivers::Handedness::Right:
        return model::Side::Right;
    case drivers::Handedness::Unknown:
        break;
    }
    return std::nullopt;
}

std::unique_ptr<drivers::TrackerDriver> openTracker(const std::string& spec,
                                                    const std::string& origin) {
    return open<drivers::TrackerDriver>(split(spec), origin, false, &Row::tracker);
}

Devices openDevices(const std::string& glove_spec, const std::string& glove_origin,
                    const std::string& tracker_spec, const std::string& tracker_origin,
                    bool read_recording) {
    const Spec glove = split(glove_spec);
    const Spec tracker = split(tracker_spec);
    Devices devices;

    // Replay drives the loop itself (the recorded ticks on the recorded samples), so it
    // takes both devices from one file rather than being two independent drivers.
    if (glove.kind == "replay" || tracker.kind == "replay") {
        if (glove.kind != "replay" || tracker.kind != "replay" || glove.arg != tracker.arg ||
            glove.arg.empty())
            throw config::ConfigError(
                (glove.kind == "replay" ? tracker_origin : glove_origin) +
                ": expected replay:FILE with the same FILE for --glove and --tracker (a "
                "recording replays both devices in lockstep with its ticks)");
        if (!read_recording)
            return devices;
        try {
            devices.recording = recording::loadInputRecording(glove.arg);
        } catch (const std::runtime_error& e) {
            throw config::ConfigError(glove_origin + ": " + e.what());
        }
        return devices;
    }

    devices.glove = open<drivers::GloveDriver>(glove, glove_origin, true, &Row::glove);
    devices.tracker = open<drivers::TrackerDriver>(tracker, tracker_origin, false, &Row::tracker);
    // One hand plays both devices: a left glove with a right tracker would mirror nothing.
    if (glove.kind == "sim" && tracker.kind == "sim" &&
        simOptions(glove, glove_origin).side != simOptions(tracker, tracker_origin).side)
        throw config::ConfigError(tracker_origin + ": " + tracker_spec + ": side differs from " +
                                  glove_origin + " " + glove_spec +
                                  " (give the same side=... to both)");
    if (tracker.kind == "sim" || glove.kind == "sim") {
        const bool from_tracker = tracker.kind == "sim";
        const sim::SimOptions o =
            from_tracker ? simOptions(tracker, tracker_origin) : simOptions(glove, glove_origin);
        devices.scenario = o.scenario;
        devices.scenario_side = o.side;
        // A scenario of two hands plays both from the one spec: its hand-1 glove and tracker
        // are a second hand's devices, as a second [[hand]] table's would be (daemon.cpp
        // planHands), each hand with the scenario's own geometry.
        const auto scenario = sim::makeScenario(o.scenario, o.side);
        if (scenario && scenario->handCount() == 2 && glove.kind == "sim" &&
            tracker.kind == "sim") {
            sim::SimOptions g = simOptions(glove, glove_origin);
            sim::SimOptions t = simOptions(tracker, tracker_origin);
            g.hand = t.hand = 1;
            HandDevice second;
            second.glove = sim::makeGlove(g);
            second.tracker = sim::makeTracker(t);
            second.glove_side = scenario->side(1);
            second.sim_hand = scenario->handGeometry(1);
            devices.more_hands.push_back(std::move(second));
            devices.sim_hand = scenario->handGeometry(0);
        }
    }
    // The glove's side, from whatever glove it is, when it already knows at opening.
    switch (devices.glove->handedness()) {
    case drivers::Handedness::Left:
        devices.glove_side = model::Side::Left;
        break;
    case drivers::Handedness::Right:
        devices.glove_side = model::Side::Right;
        break;
    case drivers::Handedness::Unknown:
        break;
    }
    return devices;
}

} // namespace handd::app
