// Liberty and Patriot drivers on a fake USB device: start-up, poses, station map, faults, sharing.
// links: handd_drivers_polhemus_usb handd_usb_fake handd_fake_core
#include <gtest/gtest.h>

#include "drivers/common/tracker_sharing.hpp"
#include "drivers/polhemus_usb/polhemus_usb.hpp"
#include "drivers/polhemus_usb/polhemus_usb_control.hpp"
#include "tests/emulators/usb_fake/fake_usb.hpp"
#include "tests/unit/harness/driver_harness.hpp"
#include "tests/unit/harness/usb_driver_check.hpp"

using namespace handd;
using namespace handd::testing;
using drivers::DeviceState;
using drivers::transport::Endpoint;
using drivers::transport::TransferType;
namespace pu = drivers::polhemus_usb;

namespace {

using Bytes = std::vector<std::uint8_t>;

Bytes text(const std::string& s) {
    return Bytes(s.begin(), s.end());
}

// The ^U0 reply as polhemus_ros_driver's liberty_protocol.h lays it out: the 8-byte header
// (command 21, payload size 4), then u16 detected and u16 active, little-endian.
Bytes stationMapReply(char tag0, char tag1, std::uint16_t detected, std::uint16_t active) {
    return {static_cast<std::uint8_t>(tag0),
            static_cast<std::uint8_t>(tag1),
            0,
            21,
            0,
            0,
            4,
            0,
            static_cast<std::uint8_t>(detected & 0xFF),
            static_cast<std::uint8_t>(detected >> 8),
            static_cast<std::uint8_t>(active & 0xFF),
            static_cast<std::uint8_t>(active >> 8)};
}

// A Liberty or Patriot: answers ^U0 with its station maps, streams the capture after C,
// stops on P.
struct Tracker {
    fake::FakeUsbDevice device;
    std::unique_ptr<drivers::TrackerDriver> driver;
    SampleLog<drivers::TrackerSample> log;

    Tracker(pu::Model model, std::uint16_t pid, std::vector<Endpoint> endpoints, int station,
            const std::string& capture_name, std::uint16_t detected, std::uint16_t active)
        : device({pu::kVendor, pid, "fake Polhemus"}, endpoints) {
        const auto in = endpoints.back().address;
        const char tag0 = model == pu::Model::Liberty ? 'L' : 'P';
        const char tag1 = model == pu::Model::Liberty ? 'Y' : 'A';
        const Bytes stream = capture(capture_name).bytes;
        device.setResponder([=](fake::FakeUsbDevice& d, std::span<const std::uint8_t> w) {
            const Bytes cmd(w.begin(), w.end());
            if (cmd == text("P"))
                d.stopStream();
            else if (cmd == Bytes{0x15, '0', '\r'})
                d.reply(in, stationMapReply(tag0, tag1, detected, active));
            else if (cmd == text("C\r"))
                d.stream(in, stream, 64, 1ms);
        });
        pu::LinkConfig config;
        config.model = model;
        config.stations = {station};
        driver =
            pu::makeTrackerOn("liberty-usb", config, pu::usbMatch(model, "", ""), device.opener());
        driver->start([this](const drivers::TrackerSample& s) { log.add(s); });
    }
    ~Tracker() { driver->stop(); }
    const drivers::DeviceHealth& health() const { return driver->health(); }
};

std::vector<Endpoint> bulk(std::uint8_t out, std::uint8_t in) {
    return {{out, TransferType::Bulk}, {in, TransferType::Bulk}};
}

std::vector<std::string> poseLines(const std::vector<drivers::TrackerSample>& samples, int station,
                                   bool stamps) {
    std::vector<std::string> out;
    for (const auto& s : samples) {
        std::string line = poseLine(station, s.position, s.orientation);
        if (stamps)
            line += " stamp " + std::to_string(s.device_stamp.value_or(0));
        out.push_back(line);
    }
    return out;
}

// The capture's pose lines of one station (frame counts dropped: they are not in a sample).
std::vector<std::string> wantPoses(const std::string& capture_name, int station, bool stamps) {
    std::vector<std::string> out;
    const std::string prefix = "pose " + std::to_string(station) + " ";
    for (const std::string& line : expected(capture_name))
        if (line.rfind(prefix, 0) == 0)
            out.push_back(stamps ? line.substr(0, line.find(" frame ")) : line);
    return out;
}

} // namespace

TEST(PolhemusUsbDriver, LibertyHsStartUpIsWrittenByteExactToItsOutEndpoint) {
    Tracker t(pu::Model::Liberty, 0xFF20, bulk(0x04, 0x88), 1, "liberty2_stream.cap", 0x3, 0x3);
    ASSERT_TRUE(waitState(t.health(), DeviceState::Streaming)) << t.health().lastError();
    const std::vector<Bytes> want{text("P"),          text("F1\r"),         text("U1\r"),
                                  text("H*,1,0,0\r"), text("O*,8,9,3,7\r"), text("@B0\r"),
                                  {0x15, '0', '\r'},  text("C\r")};
    const auto writes = t.device.writesOf(1);
    ASSERT_GE(writes.size(), want.size());
    for (std::size_t i = 0; i < want.size(); ++i)
        EXPECT_EQ(writes[i], want[i]) << "write " << i;
    for (const auto& w : t.device.writes())
        EXPECT_EQ(w.endpoint, 0x04);
}

TEST(PolhemusUsbDriver, LibertyStreamsTheStationsPosesWithDeviceStampsAndCountsFaults) {
    Tracker t(pu::Model::Liberty, 0xFF12, bulk(0x02, 0x82), 2, "liberty2_stream.cap", 0x3, 0x3);
    ASSERT_TRUE(waitState(t.health(), DeviceState::Streaming)) << t.health().lastError();
    const auto want = wantPoses("liberty2_stream.cap", 2, true);
    ASSERT_TRUE(waitFor([&] { return t.log.size() >= 2 * want.size() + 2; }, 5000ms));
    expectCycle(poseLines(t.log.all(), 2, true), want);
    // The legacy Liberty takes no @B0.
    for (const auto& w : t.device.writesOf(1))
        EXPECT_NE(w, text("@B0\r"));
    // Garbage between records: resyncs; the record with error byte 'E': a device error.
    EXPECT_GE(t.health().counters().resyncs, 1u);
    EXPECT_GE(t.health().counters().errors, 1u);
    EXPECT_NE(t.health().lastError().find("error byte 45"), std::string::npos)
        << t.health().lastError();
}

TEST(PolhemusUsbDriver, PatriotHsUsesTheDescriptorsEndpointsAndItsOwnOutputList) {
    // The facts give the Patriot HS no endpoints: the descriptor's bulk pair is used.
    Tracker t(pu::Model::Patriot, 0xEF20, bulk(0x01, 0x81), 1, "patriot1_stream.cap", 0x1, 0x1);
    ASSERT_TRUE(waitState(t.health(), DeviceState::Streaming)) << t.health().lastError();
    const auto writes = t.device.writesOf(1);
    ASSERT_GE(writes.size(), 5u);
    EXPECT_EQ(writes[4], text("O*,2,7\r"));
    for (const auto& w : t.device.writes())
        EXPECT_EQ(w.endpoint, 0x01);
    const auto want = wantPoses("patriot1_stream.cap", 1, false);
    ASSERT_TRUE(waitFor([&] { return t.log.size() >= 2 * want.size() + 2; }, 5000ms));
    expectCycle(poseLines(t.log.all(), 1, false), want);
    EXPECT_FALSE(t.log.last()->device_stamp);
}

TEST(PolhemusUsbDriver, AStationOutsideTheStationMapIsAConfigurationError) {
    Tracker t(pu::Model::Liberty, 0xFF12, bulk(0x02, 0x82), 3, "liberty2_stream.cap", 0x3, 0x3);
    ASSERT_TRUE(waitFor([&] { return t.health().counters().errors >= 1; }, 3000ms));
    EXPECT_NE(t.health().lastError().find("station 3 is not active"), std::string::npos)
        << t.health().lastError();
    EXPECT_EQ(t.health().state(), DeviceState::Connecting);
    // Never told to stream.
    for (const auto& w : t.device.writes())
        EXPECT_NE(w.bytes, text("C\r"));
}

// Station 2 has a sensor but is switched off: its records would never come, so start-up
// stops with the reason instead of streaming nothing. A map of one u32 read station 2's
// detected bit and passed.
TEST(PolhemusUsbDriver, ADetectedButInactiveStationIsAConfigurationError) {
    Tracker t(pu::Model::Liberty, 0xFF12, bulk(0x02, 0x82), 2, "liberty2_stream.cap", 0x3, 0x1);
    ASSERT_TRUE(waitFor([&] { return t.health().counters().errors >= 1; }, 3000ms));
    EXPECT_NE(t.health().lastError().find("station 2 is not active: a sensor is detected but "
                                          "the station is switched off (^U0: detected 0x0003, "
                                          "active 0x0001)"),
              std::string::npos)
        << t.health().lastError();
    EXPECT_EQ(t.health().state(), DeviceState::Connecting);
    for (const auto& w : t.device.writes())
        EXPECT_NE(w.bytes, text("C\r"));
}

// Station 1 in both maps streams, whatever the other stations' bits.
TEST(PolhemusUsbDriver, AStationInBothMapsStreams) {
    Tracker t(pu::Model::Liberty, 0xFF12, bulk(0x02, 0x82), 1, "liberty2_stream.cap", 0x3, 0x1);
    ASSERT_TRUE(waitState(t.health(), DeviceState::Streaming)) << t.health().lastError();
}

TEST(PolhemusUsbDriver, UnplugIsLostWithin100msAndReplugStreamsWithinOneSecond) {
    Tracker t(pu::Model::Liberty, 0xFF20, bulk(0x04, 0x88), 1, "liberty2_stream.cap", 0x3, 0x3);
    checkUnplugReplug(t.device, t.health());
    // The second connection ran the whole start-up again.
    const auto writes = t.device.writesOf(t.device.connections());
    ASSERT_FALSE(writes.empty());
    EXPECT_EQ(writes.front(), text("P"));
}

// Another program (a second handd) has the interface: the driver says busy, naming the
// device and the interface, writes nothing, keeps retrying, and streams once it is free.
// Busy is an error kind of its own: logged (first_of_kind) even after the device was first
// missing, which the log had already said.
TEST(PolhemusUsbDriver, AClaimedInterfaceIsBusyUntilReleased) {
    fake::FakeUsbDevice device({pu::kVendor, 0xFF20, "fake Polhemus"}, bulk(0x04, 0x88));
    device.unplug();
    device.setResponder([](fake::FakeUsbDevice& d, std::span<const std::uint8_t> w) {
        if (Bytes(w.begin(), w.end()) == Bytes{0x15, '0', '\r'})
            d.reply(0x88, stationMapReply('L', 'Y', 0x3, 0x3));
        else if (Bytes(w.begin(), w.end()) == text("C\r"))
            d.stream(0x88, capture("liberty2_stream.cap").bytes, 64, 1ms);
    });
    std::mutex mutex; // before the driver: its thread calls the listener until it is gone
    std::vector<drivers::DeviceEvent> errors;
    pu::LinkConfig config;
    config.model = pu::Model::Liberty;
    config.stations = {1};
    auto driver = pu::makeTrackerOn("liberty-usb", config, pu::usbMatch(pu::Model::Liberty, "", ""),
                                    device.opener());
    driver->setListener([&](const drivers::DeviceEvent& e) {
        std::lock_guard lock(mutex);
        if (e.kind == drivers::DeviceEvent::Kind::Error)
            errors.push_back(e);
    });
    driver->start([](const drivers::TrackerSample&) {});
    ASSERT_TRUE(waitFor([&] { return driver->health().counters().errors >= 2; }, 3000ms));
    device.holdElsewhere(true);
    device.replug();
    ASSERT_TRUE(waitFor(
        [&] { return driver->health().lastError().find("busy") != std::string::npos; }, 3000ms));
    const std::string busy = driver->health().lastError();
    EXPECT_NE(busy.find("fake Polhemus (fake bus 1 port 1): busy: interface 0 is claimed by "
                        "another program"),
              std::string::npos)
        << busy;
    EXPECT_EQ(driver->health().state(), DeviceState::Connecting);
    EXPECT_TRUE(device.writes().empty());
    EXPECT_EQ(device.connections(), 0);
    {
        std::lock_guard lock(mutex);
        ASSERT_GE(errors.size(), 3u);
        EXPECT_TRUE(errors.front().first_of_kind); // missing
        EXPECT_FALSE(errors[1].first_of_kind);     // missing again: counted only
        const auto first_busy =
            std::find_if(errors.begin(), errors.end(), [](const drivers::DeviceEvent& e) {
                return e.message.find("busy") != std::string::npos;
            });
        ASSERT_NE(first_busy, errors.end());
        EXPECT_TRUE(first_busy->first_of_kind) << first_busy->message;
    }
    device.holdElsewhere(false);
    EXPECT_TRUE(waitState(driver->health(), DeviceState::Streaming))
        << driver->health().lastError();
    driver->stop();
}

// Two hands on one Liberty: stations 2 and 1 through the sharing layer, the USB device
// opened once, each consumer with its own station's poses from the one continuous stream.
TEST(PolhemusUsbDriver, TwoStationsOfOneLibertyReachTwoConsumersFromOneOpening) {
    fake::FakeUsbDevice device({pu::kVendor, 0xFF12, "fake Polhemus"}, bulk(0x02, 0x82));
    const Bytes stream = capture("liberty2_stream.cap").bytes;
    device.setResponder([&](fake::FakeUsbDevice& d, std::span<const std::uint8_t> w) {
        const Bytes cmd(w.begin(), w.end());
        if (cmd == text("P"))
            d.stopStream();
        else if (cmd == Bytes{0x15, '0', '\r'})
            d.reply(0x82, stationMapReply('L', 'Y', 0x3, 0x3));
        else if (cmd == text("C\r"))
            d.stream(0x82, stream, 64, 1ms);
    });
    int opened = 0;
    std::vector<drivers::SensorRequest> requests;
    for (const char* spec : {"liberty-usb?station=2", "liberty-usb?station=1"})
        requests.push_back({pu::claimLibertySensor(spec),
                            [&](const std::string& s, std::span<const int> stations) {
                                ++opened;
                                pu::LinkConfig config;
                                config.model = pu::Model::Liberty;
                                config.stations.assign(stations.begin(), stations.end());
                                return pu::makeTrackerOn(s, config,
                                                         pu::usbMatch(pu::Model::Liberty, "", ""),
                                                         device.opener());
                            }});
    auto trackers = drivers::openSharedTrackers(std::move(requests));
    EXPECT_EQ(opened, 1);
    SampleLog<drivers::TrackerSample> logs[2];
    for (std::size_t i = 0; i < 2; ++i)
        trackers[i]->start([&logs, i](const drivers::TrackerSample& s) { logs[i].add(s); });
    ASSERT_TRUE(waitState(trackers[1]->health(), DeviceState::Streaming))
        << trackers[1]->health().lastError();
    const auto want2 = wantPoses("liberty2_stream.cap", 2, true);
    const auto want1 = wantPoses("liberty2_stream.cap", 1, true);
    ASSERT_TRUE(waitFor(
        [&] {
            return logs[0].size() >= 2 * want2.size() + 2 && logs[1].size() >= 2 * want1.size() + 2;
        },
        5000ms));
    for (auto& t : trackers)
        t->stop();
    EXPECT_EQ(device.connections(), 1);
    expectCycle(poseLines(logs[0].all(), 2, true), want2);
    expectCycle(poseLines(logs[1].all(), 1, true), want1);
    for (const auto& s : logs[0].all())
        EXPECT_EQ(s.sensor, 2);
    for (const auto& s : logs[1].all())
        EXPECT_EQ(s.sensor, 1);
}

// Each station a consumer asks for must be in the station map: the first one missing
// stops the start-up by name.
TEST(PolhemusUsbDriver, EveryReportedStationMustBeInTheStationMap) {
    fake::FakeUsbDevice device({pu::kVendor, 0xFF12, "fake Polhemus"}, bulk(0x02, 0x82));
    device.setResponder([](fake::FakeUsbDevice& d, std::span<const std::uint8_t> w) {
        if (Bytes(w.begin(), w.end()) == Bytes{0x15, '0', '\r'})
            d.reply(0x82, stationMapReply('L', 'Y', 0x3, 0x1));
    });
    pu::LinkConfig config;
    config.model = pu::Model::Liberty;
    config.stations = {1, 2};
    auto driver = pu::makeTrackerOn("liberty-usb", config, pu::usbMatch(pu::Model::Liberty, "", ""),
                                    device.opener());
    driver->start([](const drivers::TrackerSample&) {});
    ASSERT_TRUE(waitFor([&] { return driver->health().counters().errors >= 1; }, 3000ms));
    EXPECT_NE(driver->health().lastError().find("station 2 is not active"), std::string::npos)
        << driver->health().lastError();
    driver->stop();
}

// The help gives port= as bus-ports ("1-2.3"), the path libusb gives a device: bus, '-',
// the port numbers from the root hub joined by '.'. Anything else can match no device and
// is a spec error (exit 2 at start) naming the key, not a tracker searched for forever.
TEST(PolhemusUsbDriver, APortThatIsNotBusPortsIsASpecError) {
    for (const char* port : {"1-2", "1-2.3", "3-1.2.3.4", "12-4.1", "255-7.7.7.7.7.7.7"})
        EXPECT_NO_THROW(pu::makeLibertyTracker(std::string("liberty-usb?port=") + port)) << port;
    for (const char* port :
         {"abc", "1-", "-1", "1", "1-2.", "1-.2", "1-2..3", "1-2-3", "01-2", "1-02", "0-1", "1-0",
          "1-256", "1-2.a", " 1-2", "1-2 ", "+1-2", "1-1.2.3.4.5.6.7.8"}) {
        const std::string spec = std::string("patriot-usb?port=") + port;
        try {
            pu::makePatriotTracker(spec);
            ADD_FAILURE() << spec << " accepted";
        } catch (const drivers::SpecError& e) {
            EXPECT_EQ(e.key(), "port") << e.what();
            EXPECT_NE(std::string(e.what()).find("expected bus-ports, e.g. 1-2.3, got \"" +
                                                 std::string(port) + "\""),
                      std::string::npos)
                << e.what();
        }
    }
}
