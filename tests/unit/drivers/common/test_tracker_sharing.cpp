// Tracker specs grouped by device (the drivers' claims), a shared driver's samples by sensor.
// links: handd_drivers_flock handd_drivers_fastrak handd_drivers_polhemus_usb
#include <filesystem>
#include <fstream>
#include <unistd.h>

#include <gtest/gtest.h>

#include "drivers/common/tracker_sharing.hpp"
#include "drivers/fastrak/fastrak.hpp"
#include "drivers/flock/flock.hpp"
#include "drivers/polhemus_usb/polhemus_usb.hpp"

using namespace handd::drivers;

namespace {

// A driver that records how it was opened and emits what the test pushes, as a device
// thread would.
struct FakeTracker final : TrackerDriver {
    std::string spec_text;
    std::vector<int> sensors;
    TrackerSink sink;
    DeviceHealth health_state{DeviceState::Streaming};
    DeviceListener listener;
    int starts = 0;
    int stops = 0;

    std::string spec() const override { return spec_text; }
    void start(TrackerSink s) override {
        sink = std::move(s);
        ++starts;
    }
    void stop() override {
        if (sink)
            ++stops;
        sink = nullptr;
    }
    const DeviceHealth& health() const override { return health_state; }
    void setListener(DeviceListener l) override { listener = std::move(l); }

    void push(int sensor, double x) {
        TrackerSample s;
        s.seq = 99;
        s.sensor = sensor;
        s.position = {x, 0, 0};
        if (sink)
            sink(s);
    }
};

struct Opened {
    std::vector<FakeTracker*> drivers;
};

OpenSensors fakeOpen(Opened& opened) {
    return [&opened](const std::string& spec, std::span<const int> sensors) {
        auto d = std::make_unique<FakeTracker>();
        d->spec_text = spec;
        d->sensors.assign(sensors.begin(), sensors.end());
        opened.drivers.push_back(d.get());
        return d;
    };
}

std::vector<SensorRequest> flockRequests(Opened& opened, std::initializer_list<std::string> specs) {
    std::vector<SensorRequest> out;
    for (const std::string& s : specs)
        out.push_back({flock::claimSensor(s), fakeOpen(opened)});
    return out;
}

std::string sharingError(std::vector<SensorRequest> requests, std::size_t first,
                         std::size_t second) {
    try {
        openSharedTrackers(std::move(requests));
    } catch (const SharingError& e) {
        EXPECT_EQ(e.first(), first);
        EXPECT_EQ(e.second(), second);
        return e.what();
    }
    ADD_FAILURE() << "no SharingError";
    return {};
}

} // namespace

TEST(TrackerSharing, TwoBirdsOfOneFlockOpenOneDriverForBoth) {
    Opened opened;
    const auto trackers = openSharedTrackers(flockRequests(
        opened, {"flock:/dev/null?birds=2&bird=1", "flock:/dev/null?bird=2&birds=2"}));
    ASSERT_EQ(trackers.size(), 2u);
    ASSERT_EQ(opened.drivers.size(), 1u) << "the flock was opened twice";
    EXPECT_EQ(opened.drivers[0]->sensors, (std::vector<int>{1, 2}));
    EXPECT_EQ(opened.drivers[0]->spec_text, "flock:/dev/null?birds=2&bird=1");
    EXPECT_EQ(trackers[0]->spec(), "flock:/dev/null?birds=2&bird=1");
    EXPECT_EQ(trackers[1]->spec(), "flock:/dev/null?bird=2&birds=2");
    // One link, one health: both hands see the same state and counters.
    EXPECT_EQ(&trackers[0]->health(), &opened.drivers[0]->health_state);
    EXPECT_EQ(&trackers[1]->health(), &opened.drivers[0]->health_state);
}

TEST(TrackerSharing, EachSensorsSamplesGoToItsOwnSinkNumberedPerSink) {
    Opened opened;
    const auto trackers = openSharedTrackers(flockRequests(
        opened, {"flock:/dev/null?birds=3&bird=3", "flock:/dev/null?birds=3&bird=1"}));
    std::vector<TrackerSample> first, second;
    trackers[0]->start([&](const TrackerSample& s) { first.push_back(s); });
    trackers[1]->start([&](const TrackerSample& s) { second.push_back(s); });
    FakeTracker& device = *opened.drivers[0];
    EXPECT_EQ(device.starts, 1) << "the device starts once for both";
    for (int i = 0; i < 3; ++i) {
        device.push(3, 30.0 + i);
        device.push(1, 10.0 + i);
        device.push(2, 20.0); // on the FBB, reported to nobody
    }
    ASSERT_EQ(first.size(), 3u);
    ASSERT_EQ(second.size(), 3u);
    for (std::size_t i = 0; i < 3; ++i) {
        EXPECT_EQ(first[i].sensor, 3);
        EXPECT_EQ(first[i].position[0], 30.0 + static_cast<double>(i));
        EXPECT_EQ(first[i].seq, i + 1);
        EXPECT_EQ(second[i].sensor, 1);
        EXPECT_EQ(second[i].position[0], 10.0 + static_cast<double>(i));
        EXPECT_EQ(second[i].seq, i + 1);
    }
}

TEST(TrackerSharing, TheDeviceRunsUntilItsLastHandleStops) {
    Opened opened;
    auto trackers = openSharedTrackers(flockRequests(
        opened, {"flock:/dev/null?birds=2&bird=1", "flock:/dev/null?birds=2&bird=2"}));
    int a = 0, b = 0;
    trackers[0]->start([&](const TrackerSample&) { ++a; });
    trackers[1]->start([&](const TrackerSample&) { ++b; });
    FakeTracker& device = *opened.drivers[0];
    trackers[0]->stop();
    trackers[0]->stop(); // idempotent
    EXPECT_EQ(device.stops, 0) << "hand 2 still uses the device";
    device.push(1, 1.0);
    device.push(2, 2.0);
    EXPECT_EQ(a, 0) << "a stopped handle's sink was called";
    EXPECT_EQ(b, 1);
    trackers[1].reset(); // destroying a handle stops it
    EXPECT_EQ(device.stops, 1);
    trackers[0]->start([&](const TrackerSample&) { ++a; });
    EXPECT_EQ(device.starts, 2);
    device.push(1, 1.0);
    EXPECT_EQ(a, 1);
}

TEST(TrackerSharing, TheSharedLinksEventsReachEveryHandlesListener) {
    Opened opened;
    const auto trackers = openSharedTrackers(flockRequests(
        opened, {"flock:/dev/null?birds=2&bird=1", "flock:/dev/null?birds=2&bird=2"}));
    std::vector<std::string> heard;
    trackers[0]->setListener([&](const DeviceEvent& e) { heard.push_back("1 " + e.message); });
    trackers[1]->setListener([&](const DeviceEvent& e) { heard.push_back("2 " + e.message); });
    ASSERT_TRUE(opened.drivers[0]->listener);
    opened.drivers[0]->listener(DeviceEvent{DeviceEvent::Kind::State, DeviceState::Lost, "gone"});
    EXPECT_EQ(heard, (std::vector<std::string>{"1 gone", "2 gone"}));
}

TEST(TrackerSharing, ALoneSpecGetsItsFactorysDriverUnwrapped) {
    Opened opened;
    const auto trackers = openSharedTrackers(flockRequests(
        opened, {"flock:/dev/null?birds=2&bird=2", "flock:/dev/zero?birds=2&bird=2"}));
    ASSERT_EQ(opened.drivers.size(), 2u) << "two ports are two devices";
    EXPECT_EQ(trackers[0].get(), opened.drivers[0]);
    EXPECT_EQ(trackers[1].get(), opened.drivers[1]);
    EXPECT_EQ(opened.drivers[0]->sensors, (std::vector<int>{2}));
}

TEST(TrackerSharing, ASymlinkToThePortNamesTheSameDevice) {
    const auto dir =
        std::filesystem::temp_directory_path() / ("handd-sharing-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    std::ofstream(dir / "ttyUSB0").put('x');
    std::filesystem::create_symlink(dir / "ttyUSB0", dir / "by-id");
    Opened opened;
    const auto trackers = openSharedTrackers(
        flockRequests(opened, {"flock:" + (dir / "ttyUSB0").string() + "?birds=2&bird=1",
                               "flock:" + (dir / "by-id").string() + "?birds=2&bird=2"}));
    std::filesystem::remove_all(dir);
    EXPECT_EQ(opened.drivers.size(), 1u);
}

TEST(TrackerSharing, DifferentSettingsForOneDeviceAreAnErrorNamingBothSpecs) {
    Opened opened;
    const std::string what =
        sharingError(flockRequests(opened, {"flock:/dev/null?birds=2&bird=1",
                                            "flock:/dev/null?birds=2&bird=2&baud=9600"}),
                     0, 1);
    EXPECT_NE(what.find("\"flock:/dev/null?birds=2&bird=1\""), std::string::npos) << what;
    EXPECT_NE(what.find("\"flock:/dev/null?birds=2&bird=2&baud=9600\""), std::string::npos) << what;
    EXPECT_NE(what.find("different \"baud\" (115200 and 9600)"), std::string::npos) << what;
    EXPECT_TRUE(opened.drivers.empty()) << "a driver was opened before the error";

    const std::string birds = sharingError(
        flockRequests(opened, {"flock:/dev/null?birds=2&bird=1", "flock:/dev/null?birds=3&bird=2",
                               "flock:/dev/null?birds=2&bird=2"}),
        0, 1);
    EXPECT_NE(birds.find("different \"birds\" (2 and 3)"), std::string::npos) << birds;
}

TEST(TrackerSharing, TheSameSensorTwiceIsAnErrorNamingBothSpecs) {
    Opened opened;
    const std::string what = sharingError(
        flockRequests(opened, {"flock:/dev/null?birds=2&bird=2", "flock:/dev/zero?birds=2&bird=1",
                               "flock:/dev/null?bird=2&birds=2"}),
        0, 2);
    EXPECT_NE(what.find("the same bird 2"), std::string::npos) << what;
    EXPECT_NE(what.find("\"flock:/dev/null?bird=2&birds=2\""), std::string::npos) << what;

    std::vector<SensorRequest> stations;
    for (const char* s : {"fastrak:/dev/null?station=1", "fastrak:/dev/null"})
        stations.push_back({fastrak::claimSensor(s), fakeOpen(opened)});
    EXPECT_NE(sharingError(std::move(stations), 0, 1).find("the same station 1"),
              std::string::npos);
}

TEST(TrackerSharing, ABirdBeyondTheFbbIsTheSpecsOwnError) {
    try {
        flock::claimSensor("flock:/dev/null?birds=2&bird=3");
        FAIL() << "bird 3 of 2 was claimed";
    } catch (const SpecError& e) {
        EXPECT_EQ(e.key(), "bird");
        EXPECT_NE(std::string(e.what()).find("is not on an FBB of birds=2"), std::string::npos)
            << e.what();
    }
    const int beyond[] = {1, 3};
    EXPECT_THROW(flock::makeTracker("flock:/dev/null?birds=2", beyond), SpecError);
}

TEST(TrackerSharing, ClaimsNameTheDeviceAndItsSettingsButNotTheSensor) {
    const SensorClaim f = fastrak::claimSensor("fastrak:/dev/null?station=3&format=ascii");
    EXPECT_EQ(f.device, "fastrak:/dev/null");
    EXPECT_EQ(f.selector, "station");
    EXPECT_EQ(f.sensor, 3);
    EXPECT_EQ(f.options, (std::map<std::string, std::string, std::less<>>{{"baud", "9600"},
                                                                          {"format", "ascii"}}));

    // A USB tracker is the device its serial and port keys find; its hemisphere is shared.
    const SensorClaim l =
        polhemus_usb::claimLibertySensor("liberty-usb?station=2&serial=L123&hemisphere=aft");
    EXPECT_EQ(l.device, "liberty-usb?serial=L123&port=");
    EXPECT_EQ(l.sensor, 2);
    EXPECT_EQ(l.options, (std::map<std::string, std::string, std::less<>>{{"hemisphere", "aft"}}));
    Opened opened;
    std::vector<SensorRequest> two;
    for (const char* s : {"liberty-usb?station=2&serial=L123", "liberty-usb?serial=L123&station=1",
                          "liberty-usb?station=1&serial=L999"})
        two.push_back({polhemus_usb::claimLibertySensor(s), fakeOpen(opened)});
    const auto trackers = openSharedTrackers(std::move(two));
    ASSERT_EQ(opened.drivers.size(), 2u);
    EXPECT_EQ(opened.drivers[0]->sensors, (std::vector<int>{2, 1}));
    EXPECT_EQ(opened.drivers[1]->sensors, (std::vector<int>{1}));
}
