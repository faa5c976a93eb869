// [[hand]] tables: each hand's keys, and every error of the two-hand form, with its message.
// links: handd_app handd_config handd_drivers_api handd_recording_input handd_runtime
#include <filesystem>
#include <fstream>

#include <sys/stat.h>

#include <gtest/gtest.h>

#include "config/config_error.hpp"
#include "daemon/app/hand_devices.hpp"
#include "daemon/app/options.hpp"
#include "daemon/app/status_line.hpp"
#include "tests/unit/app/parse_options.hpp"

using namespace handd;

namespace {

using handd::testing::parse;
using handd::testing::writeTemp;

// What the daemon prints for a config file (and flags), exit status 2 expected.
std::string refused(const std::string& name, const std::string& text,
                    std::vector<std::string> flags = {}) {
    const std::string path = writeTemp(name, text);
    flags.insert(flags.begin(), {"--config", path});
    const auto out = parse(flags);
    EXPECT_FALSE(out.options) << name;
    EXPECT_EQ(out.exit_code, 2) << name;
    return out.output;
}

std::string openError(const std::vector<app::HandOptions>& hands) {
    try {
        app::openHands(hands);
    } catch (const config::ConfigError& e) {
        return e.what();
    }
    return "";
}

app::HandOptions hand(std::string glove, std::string tracker, std::string name) {
    app::HandOptions h;
    h.glove = std::move(glove);
    h.glove_origin = "rig.toml: " + name + ".glove";
    h.tracker = std::move(tracker);
    h.tracker_origin = "rig.toml: " + name + ".tracker";
    h.origin = "rig.toml: " + name;
    return h;
}

constexpr const char* kTwoHands = R"([[hand]]
side = "right"
glove = "cyberglove:/dev/ttyUSB0"
tracker = "flock:/dev/ttyUSB2?birds=2&bird=1"
hand = "right.toml"
calibration = "me-right.toml"
tracker_from_wrist = { position = [0.0, -0.06, 0.02] }

[[hand]]
side = "left"
glove = "cyberglove:/dev/ttyUSB1"
tracker = "flock:/dev/ttyUSB2?birds=2&bird=2"
calibration = "/etc/handd/me-left.toml"
world_from_transmitter = { position = [0.0, 0.0, 1.0] }
hemisphere = "lower"
units = "cm"
)";

} // namespace

TEST(HandTables, EachHandHasItsSideDevicesFilesAndMounting) {
    const std::string path = writeTemp("hands_ok.toml", kTwoHands);
    const auto out = parse({"--config", path});
    ASSERT_TRUE(out.options) << out.output;
    const auto hands = app::handsOf(*out.options);
    ASSERT_EQ(hands.size(), 2u);
    EXPECT_EQ(hands[0].side, model::Side::Right);
    EXPECT_EQ(hands[1].side, model::Side::Left);
    EXPECT_EQ(hands[1].side_origin, path + ": hand[1].side");
    EXPECT_EQ(hands[0].glove, "cyberglove:/dev/ttyUSB0");
    EXPECT_EQ(hands[0].glove_origin, path + ": hand[0].glove");
    EXPECT_EQ(hands[1].tracker, "flock:/dev/ttyUSB2?birds=2&bird=2");
    EXPECT_EQ(hands[1].tracker_origin, path + ": hand[1].tracker");
    EXPECT_EQ(hands[0].hand_file, ::testing::TempDir() + "right.toml"); // beside the config
    EXPECT_EQ(hands[0].calibration_file, ::testing::TempDir() + "me-right.toml");
    EXPECT_EQ(hands[1].calibration_file, "/etc/handd/me-left.toml");
    EXPECT_TRUE(hands[1].hand_file.empty());
    ASSERT_TRUE(hands[0].tracker_from_wrist);
    EXPECT_EQ(hands[0].tracker_from_wrist->position.y, -0.06);
    EXPECT_FALSE(hands[1].tracker_from_wrist);
    ASSERT_TRUE(hands[1].world_from_transmitter);
    EXPECT_EQ(hands[1].world_from_transmitter->position.z, 1.0);
    ASSERT_TRUE(hands[1].hemisphere);
    EXPECT_EQ(hands[1].hemisphere->z, 1.0);
    EXPECT_EQ(hands[1].metres_per_unit, 0.01);
    EXPECT_FALSE(hands[0].metres_per_unit);
}

// No table: the flags and single-hand keys are the one hand, exactly as before.
TEST(HandTables, WithoutTablesTheSingleHandFormIsTheOneHand) {
    const std::string path = writeTemp("one_hand.toml", "glove = \"sim:roll-sphere\"\n");
    const auto out = parse({"--config", path, "--tracker", "sim:demo", "--hand", "h.toml"});
    ASSERT_TRUE(out.options) << out.output;
    EXPECT_TRUE(out.options->hands.empty());
    const auto hands = app::handsOf(*out.options);
    ASSERT_EQ(hands.size(), 1u);
    EXPECT_EQ(hands[0].glove, "sim:roll-sphere");
    EXPECT_EQ(hands[0].glove_origin, path + ": glove");
    EXPECT_EQ(hands[0].tracker, "sim:demo");
    EXPECT_EQ(hands[0].tracker_origin, "--tracker");
    EXPECT_EQ(hands[0].hand_file, "h.toml");
    EXPECT_FALSE(hands[0].side);
}

TEST(HandTables, TheTablesOwnErrorsNameTheFileAndTheKey) {
    std::string e = refused("three.toml", std::string(kTwoHands) +
                                              "[[hand]]\nside = \"left\"\nglove = \"sim\"\n"
                                              "tracker = \"sim\"\n");
    EXPECT_NE(e.find("three.toml: hand: expected at most 2 [[hand]] tables (got 3)"),
              std::string::npos)
        << e;
    e = refused("no_glove.toml", "[[hand]]\ntracker = \"sim\"\n");
    EXPECT_NE(e.find("no_glove.toml: hand[0].glove: expected a glove spec (each [[hand]] names "
                     "its glove)"),
              std::string::npos)
        << e;
    e = refused("no_tracker.toml", "[[hand]]\nglove = \"sim\"\n");
    EXPECT_NE(e.find("no_tracker.toml: hand[0].tracker: expected a tracker spec"),
              std::string::npos)
        << e;
    e = refused("no_side.toml", "[[hand]]\nside = \"right\"\nglove = \"sim\"\ntracker = \"sim\"\n"
                                "[[hand]]\nglove = \"sim?side=left\"\ntracker = \"sim\"\n");
    EXPECT_NE(e.find("no_side.toml: hand[1].side: expected left or right (with two hands each "
                     "[[hand]] says its side)"),
              std::string::npos)
        << e;
    e = refused("bad_side.toml", "[[hand]]\nside = \"up\"\nglove = \"sim\"\ntracker = \"sim\"\n");
    EXPECT_NE(e.find("bad_side.toml: hand[0].side: expected left or right (got \"up\")"),
              std::string::npos)
        << e;
    e = refused("bad_key.toml", "[[hand]]\nglove = \"sim\"\ntracker = \"sim\"\nspec = \"x\"\n");
    EXPECT_NE(e.find("bad_key.toml: hand[0].spec: expected no such key (known: side, glove, "
                     "tracker, hand, calibration, tracker_from_wrist"),
              std::string::npos)
        << e;
    e = refused("bad_units.toml", "[[hand]]\nglove = \"sim\"\ntracker = \"sim\"\nunits = \"ft\"\n");
    EXPECT_NE(e.find("bad_units.toml: hand[0].units: expected m, cm, mm or in"), std::string::npos)
        << e;
    e = refused("replay.toml", "[[hand]]\nglove = \"replay:a.rec\"\ntracker = \"sim\"\n");
    EXPECT_NE(e.find("replay.toml: hand[0].glove: expected a device, not a replay"),
              std::string::npos)
        << e;
}

// Both forms at once would leave open which hand a single-hand key is for.
TEST(HandTables, MixingThemWithTheSingleHandFormIsAnError) {
    const std::string table = "[[hand]]\nglove = \"sim\"\ntracker = \"sim\"\n";
    for (const auto& [name, key, text] :
         {std::tuple{"mix_glove.toml", "glove", "glove = \"sim\"\n"},
          {"mix_tracker.toml", "tracker", "tracker = \"sim\"\n"},
          {"mix_calibration.toml", "calibration", "calibration = \"c.toml\"\n"}}) {
        const std::string e = refused(name, std::string(text) + table);
        EXPECT_NE(e.find(std::string(name) + ": " + key +
                         ": expected no single-hand key beside [[hand]] tables (give it in each "
                         "hand's table, as hand[0]." +
                         key + ")"),
                  std::string::npos)
            << e;
    }
    std::string e = refused("mix_spec.toml", table + "[tracker]\nspec = \"sim\"\n");
    EXPECT_NE(e.find("mix_spec.toml: tracker.spec: expected no single-hand key beside [[hand]] "
                     "tables (give it in each hand's table, as hand[0].tracker)"),
              std::string::npos)
        << e;
    e = refused("mix_wrist.toml",
                table + "[tracker]\ntracker_from_wrist = { position = [0.0, 0.0, 0.0] }\n");
    EXPECT_NE(e.find("mix_wrist.toml: tracker.tracker_from_wrist: expected no single-hand key"),
              std::string::npos)
        << e;
    // The placement and the filter of [tracker] are every hand's: no mix.
    const std::string shared =
        writeTemp("shared_tracker.toml",
                  table + "[tracker]\nhemisphere = \"lower\"\nfilter = \"one-euro\"\n");
    EXPECT_TRUE(parse({"--config", shared}).options);
    for (const auto& [flag, key] : {std::pair{"--glove", "glove"},
                                    {"--tracker", "tracker"},
                                    {"--hand", "hand"},
                                    {"--calibration", "calibration"}}) {
        e = refused("mix_flag.toml", table, {flag, "x"});
        EXPECT_NE(e.find(std::string(flag) +
                         ": expected no single-hand flag beside the [[hand]] tables of " +
                         ::testing::TempDir() +
                         "mix_flag.toml (give it in each hand's table, "
                         "as hand[0]." +
                         key + ")"),
                  std::string::npos)
            << e;
    }
}

TEST(HandTables, TwoHandsOnOneGloveAreAnErrorNamingBoth) {
    const std::string e =
        openError({hand("cyberglove:/dev/handd-none-a", "sim", "hand[0]"),
                   hand("cyberglove:/dev/handd-none-a?baud=9600", "sim", "hand[1]")});
    EXPECT_EQ(e, "rig.toml: hand[1].glove and rig.toml: hand[0].glove: "
                 "\"cyberglove:/dev/handd-none-a?baud=9600\" and \"cyberglove:/dev/handd-none-a\" "
                 "name one glove (/dev/handd-none-a): each hand needs a glove of its own");
    // A symlink to the same port is the same glove.
    const std::string dir = ::testing::TempDir();
    const std::string port = dir + "hand-port", link = dir + "hand-port-link";
    std::ofstream(port) << "";
    std::filesystem::remove(link);
    std::filesystem::create_symlink(port, link);
    EXPECT_NE(openError({hand("cyberglove:" + port, "sim", "hand[0]"),
                         hand("cyberglove:" + link, "sim", "hand[1]")})
                  .find("name one glove (" + std::filesystem::canonical(port).string() + ")"),
              std::string::npos);
    // USB gloves by their serial: none twice is "the first found" twice.
    EXPECT_NE(openError({hand("5dt-usb", "sim", "hand[0]"), hand("5dt-usb", "sim", "hand[1]")})
                  .find("name one glove (5dt-usb?serial=)"),
              std::string::npos);
    EXPECT_EQ(app::gloveDevice("5dt-usb?serial=A"), "5dt-usb?serial=A");
    EXPECT_NE(app::gloveDevice("5dt-usb?serial=A"), app::gloveDevice("5dt-usb?serial=B"));
    EXPECT_EQ(app::gloveDevice("sim:demo"), "") << "a sim glove is a device of its own";
}

// devices.md #6: any two devices on one serial port, not only two gloves: the port by its
// path with symlinks resolved, or by its device number, or (not there yet: not plugged in) by
// the path as given. Two birds of one Flock, the USB kinds and sim stay legal.
TEST(HandTables, TwoDevicesOnOneSerialPortAreAnErrorNamingBoth) {
    // Hand 0's glove and hand 1's tracker, on a path that does not exist (yet).
    EXPECT_EQ(
        openError({hand("cyberglove:/dev/handd-none-a", "sim", "hand[0]"),
                   hand("sim?side=left", "fastrak:/dev/handd-none-a?station=2", "hand[1]")}),
        "rig.toml: hand[1].tracker and rig.toml: hand[0].glove: "
        "\"fastrak:/dev/handd-none-a?station=2\" and \"cyberglove:/dev/handd-none-a\" name "
        "one serial port (/dev/handd-none-a): a glove and a tracker each need a port of their "
        "own");
    // One hand's glove and tracker, the tracker through a symlink to the glove's port.
    const std::string dir = ::testing::TempDir();
    const std::string port = dir + "shared-port", link = dir + "shared-port-link";
    std::ofstream(port) << "";
    std::filesystem::remove(link);
    std::filesystem::create_symlink(port, link);
    const std::string canonical = std::filesystem::canonical(port).string();
    const std::string e = openError({hand("5dt:" + port, "flock:" + link, "hand[0]")});
    EXPECT_EQ(e, "rig.toml: hand[0].tracker and rig.toml: hand[0].glove: \"flock:" + link +
                     "\" and \"5dt:" + port + "\" name one serial port (" + canonical +
                     "): a glove and a tracker each need a port of their own");
    // Two trackers of different kinds on one port: two devices, one port.
    EXPECT_NE(openError({hand("sim", "flock:" + port, "hand[0]"),
                         hand("sim?side=left", "fastrak:" + link, "hand[1]")})
                  .find("name one serial port (" + canonical + "): "),
              std::string::npos);
    // Two nodes of one device (the same device number), where the system has them.
    struct stat a {
    }, b{};
    if (stat("/dev/ptmx", &a) == 0 && stat("/dev/pts/ptmx", &b) == 0 && S_ISCHR(a.st_mode) &&
        S_ISCHR(b.st_mode) && a.st_rdev == b.st_rdev &&
        std::filesystem::canonical("/dev/ptmx") != std::filesystem::canonical("/dev/pts/ptmx")) {
        EXPECT_NE(openError({hand("cyberglove:/dev/ptmx", "fastrak:/dev/pts/ptmx", "hand[0]")})
                      .find("name one serial port (" +
                            std::filesystem::canonical("/dev/ptmx").string() + ", also " +
                            std::filesystem::canonical("/dev/pts/ptmx").string() + "): "),
                  std::string::npos);
    }
    // Legal: two birds of one Flock, also through the symlink; separate ports; USB and sim.
    EXPECT_EQ(
        openError(
            {hand("cyberglove:/dev/handd-none-b", "flock:" + port + "?birds=2&bird=1", "hand[0]"),
             hand("cyberglove:/dev/handd-none-c", "flock:" + link + "?birds=2&bird=2", "hand[1]")}),
        "");
    EXPECT_EQ(openError({hand("5dt-usb", "liberty-usb?station=1", "hand[0]"),
                         hand("sim:demo?side=left", "liberty-usb?station=2", "hand[1]")}),
              "");
    EXPECT_EQ(
        openError({hand("cyberglove:/dev/handd-none-d", "flock:/dev/handd-none-e", "hand[0]")}),
        "");
}

// A glove is bound by its spec; one that reports the other side is on the wrong hand.
TEST(HandTables, AGloveReportingTheOtherSideThanItsTableIsAnErrorNamingBoth) {
    app::HandOptions left = hand("sim:demo", "sim:demo", "hand[1]");
    left.side = model::Side::Left;
    left.side_origin = "rig.toml: hand[1].side";
    app::HandOptions right = hand("sim:demo", "sim:demo", "hand[0]");
    right.side = model::Side::Right;
    right.side_origin = "rig.toml: hand[0].side";
    const std::string e = openError({right, left});
    EXPECT_EQ(e, "rig.toml: hand[1].side: left, but rig.toml: hand[1].glove \"sim:demo\" is a "
                 "right glove (is each glove in its own hand's table?)");
    left.glove = "sim:demo?side=left";
    const std::string sides = openError({right, left});
    EXPECT_EQ(sides, "rig.toml: hand[1].tracker: sim:demo: side differs from rig.toml: "
                     "hand[1].glove sim:demo?side=left (give the same side=... to both)");
    left.tracker = "sim:demo?side=left";
    const app::Devices d = app::openHands({right, left});
    ASSERT_EQ(d.more_hands.size(), 1u);
    EXPECT_EQ(d.glove->spec(), "sim:demo");
    EXPECT_EQ(d.more_hands[0].glove->spec(), "sim:demo?side=left");
    EXPECT_EQ(d.more_hands[0].glove_side, model::Side::Left);
    EXPECT_EQ(d.scenario, "demo");
}

// Two birds of one Flock: one device, each hand its own bird; inconsistent specs name both.
TEST(HandTables, TrackersOfTheTablesShareTheirDevice) {
    const app::Devices d =
        app::openHands({hand("sim", "flock:/dev/handd-none?birds=2&bird=1", "hand[0]"),
                        hand("sim?side=left", "flock:/dev/handd-none?birds=2&bird=2", "hand[1]")});
    ASSERT_EQ(d.more_hands.size(), 1u);
    EXPECT_EQ(&d.tracker->health(), &d.more_hands[0].tracker->health());
    EXPECT_EQ(d.more_hands[0].tracker->spec(), "flock:/dev/handd-none?birds=2&bird=2");
    const std::string e =
        openError({hand("sim", "flock:/dev/handd-none?birds=2&bird=1", "hand[0]"),
                   hand("sim?side=left", "flock:/dev/handd-none?birds=2&bird=1", "hand[1]")});
    EXPECT_NE(e.find("rig.toml: hand[1].tracker and rig.toml: hand[0].tracker"), std::string::npos)
        << e;
}

// Two hands' devices in the status line: each after its hand, in the runtime's order.
TEST(HandTables, TheStatusLineNamesEachDevicesHand) {
    v1::Status status;
    for (int i = 0; i < 4; ++i) {
        auto* d = status.add_devices();
        d->set_role(i % 2 == 0 ? v1::DEVICE_ROLE_GLOVE : v1::DEVICE_ROLE_TRACKER);
        d->set_state(i == 3 ? v1::DEVICE_STATE_LOST : v1::DEVICE_STATE_STREAMING);
        d->set_sample_rate_hz(100.0 + i);
        d->set_hand(static_cast<std::uint32_t>(i / 2));
    }
    EXPECT_EQ(app::deviceLine(status),
              "hand 0 glove streaming 100 Hz 0 resyncs 0 errors 0 reconnects | "
              "hand 0 tracker streaming 101 Hz 0 resyncs 0 errors 0 reconnects | "
              "hand 1 glove streaming 102 Hz 0 resyncs 0 errors 0 reconnects | "
              "hand 1 tracker LOST 103 Hz 0 resyncs 0 errors 0 reconnects | ");
}
