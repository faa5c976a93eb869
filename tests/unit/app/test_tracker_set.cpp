// app::openTrackers: several hands' tracker specs, shared where they name one device.
// links: handd_app handd_config handd_drivers_api
#include <string>

#include <gtest/gtest.h>

#include "config/config_error.hpp"
#include "daemon/app/tracker_set.hpp"

using namespace handd;

namespace {

std::string configError(const std::vector<app::TrackerSpec>& specs) {
    try {
        app::openTrackers(specs);
    } catch (const config::ConfigError& e) {
        return e.what();
    }
    return "";
}

} // namespace

// Nothing is opened until start(): the drivers exist, their ports need not.
TEST(TrackerSet, TwoBirdsOfOneFlockShareOneLinkAndKeepTheirSpecs) {
    const auto t = app::openTrackers({{"flock:/dev/handd-none?birds=2&bird=1", "hand 1: tracker"},
                                      {"flock:/dev/handd-none?birds=2&bird=2", "hand 2: tracker"}});
    ASSERT_EQ(t.size(), 2u);
    EXPECT_EQ(t[0]->spec(), "flock:/dev/handd-none?birds=2&bird=1");
    EXPECT_EQ(t[1]->spec(), "flock:/dev/handd-none?birds=2&bird=2");
    EXPECT_EQ(&t[0]->health(), &t[1]->health()) << "two drivers for one flock";
}

TEST(TrackerSet, DifferentDevicesAndKindsStaySeparate) {
    const auto t = app::openTrackers({{"fastrak:/dev/handd-a?station=1", "hand 1: tracker"},
                                      {"fastrak:/dev/handd-b?station=1", "hand 2: tracker"},
                                      {"sim:demo", "hand 3: tracker"},
                                      {"fastrak:/dev/handd-a?station=2", "hand 4: tracker"}});
    ASSERT_EQ(t.size(), 4u);
    EXPECT_NE(&t[0]->health(), &t[1]->health());
    EXPECT_EQ(&t[0]->health(), &t[3]->health());
    EXPECT_EQ(t[2]->spec().rfind("sim", 0), 0u);
}

TEST(TrackerSet, OneHandsSpecOpensAsItAlwaysDid) {
    const auto t = app::openTrackers({{"flock:/dev/handd-none?birds=2&bird=2", "--tracker"}});
    ASSERT_EQ(t.size(), 1u);
    EXPECT_EQ(t[0]->spec(), "flock:/dev/handd-none?birds=2&bird=2");
    EXPECT_EQ(t[0]->health().state(), drivers::DeviceState::Connecting);
}

TEST(TrackerSet, SpecsNamingOneDeviceInconsistentlyNameBothOrigins) {
    const std::string baud = configError(
        {{"flock:/dev/handd-none?birds=2&bird=1", "hands.toml: hand 1: tracker"},
         {"flock:/dev/handd-none?birds=2&bird=2&baud=9600", "hands.toml: hand 2: tracker"}});
    EXPECT_NE(baud.find("hands.toml: hand 2: tracker and hands.toml: hand 1: tracker"),
              std::string::npos)
        << baud;
    EXPECT_NE(baud.find("different \"baud\""), std::string::npos) << baud;

    const std::string twice =
        configError({{"fastrak:/dev/handd-none", "hand 1: tracker"},
                     {"fastrak:/dev/handd-none?station=1", "hand 2: tracker"}});
    EXPECT_NE(twice.find("the same station 1"), std::string::npos) << twice;

    const std::string beyond =
        configError({{"flock:/dev/handd-none?birds=2&bird=3", "hand 2: tracker"}});
    EXPECT_EQ(beyond.rfind("hand 2: tracker: ", 0), 0u) << beyond;
    EXPECT_NE(beyond.find("is not on an FBB of birds=2"), std::string::npos) << beyond;
}

TEST(TrackerSet, UsbTrackersShareByTheirSerialAndPortKeys) {
    const auto t = app::openTrackers({{"trakstar-usb?sensor=1", "hand 1: tracker"},
                                      {"trakstar-usb?sensor=2", "hand 2: tracker"},
                                      {"liberty-usb?station=1&serial=A", "hand 3: tracker"},
                                      {"liberty-usb?serial=A&station=2", "hand 4: tracker"},
                                      {"liberty-usb?serial=B&station=2", "hand 5: tracker"}});
    EXPECT_EQ(&t[0]->health(), &t[1]->health());
    EXPECT_EQ(&t[2]->health(), &t[3]->health());
    EXPECT_NE(&t[3]->health(), &t[4]->health());
}
