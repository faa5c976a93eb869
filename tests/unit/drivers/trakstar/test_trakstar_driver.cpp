// The trakSTAR driver on a fake USB device: start-up bytes, polled records, scaling, faults.
// links: handd_drivers_trakstar handd_usb_fake handd_fake_core
#include <algorithm>
#include <mutex>

#include <gtest/gtest.h>

#include "drivers/common/tracker_sharing.hpp"
#include "drivers/trakstar/trakstar.hpp"
#include "drivers/trakstar/trakstar_control.hpp"
#include "tests/emulators/usb_fake/fake_usb.hpp"
#include "tests/unit/harness/driver_harness.hpp"
#include "tests/unit/harness/usb_driver_check.hpp"

using namespace handd;
using namespace handd::testing;
using drivers::DeviceState;
using drivers::transport::Endpoint;
using drivers::transport::TransferType;
namespace ts = drivers::trakstar;

namespace {

using Bytes = std::vector<std::uint8_t>;

// A trakSTAR: answers O 3 with the scaling, each addressed B with the capture's next record
// worth of bytes (garbage and all).
struct Tracker {
    fake::FakeUsbDevice device;
    std::unique_ptr<drivers::TrackerDriver> driver;
    SampleLog<drivers::TrackerSample> log;

    Tracker(std::uint16_t vid, const std::string& capture_name, ts::Format format, int sensor,
            std::uint8_t scaling = 0)
        : device({vid, 0x1005, "fake trakSTAR"},
                 {{0x02, TransferType::Bulk}, {0x86, TransferType::Bulk}}) {
        auto bytes = std::make_shared<Bytes>(capture(capture_name).bytes);
        auto next = std::make_shared<std::size_t>(0);
        const std::size_t size = 2 * ts::formatWords(format);
        const auto address = static_cast<std::uint8_t>(0xF0 + sensor);
        device.setResponder([=](fake::FakeUsbDevice& d, std::span<const std::uint8_t> w) {
            const Bytes cmd(w.begin(), w.end());
            if (cmd == Bytes{'O', 3}) {
                d.reply(0x86, Bytes{scaling, 0});
            } else if (cmd == Bytes{address, 'B'}) {
                Bytes chunk;
                for (std::size_t i = 0; i < size; ++i, *next = (*next + 1) % bytes->size())
                    chunk.push_back((*bytes)[*next]);
                d.reply(0x86, chunk);
            }
        });
        ts::LinkConfig config;
        config.sensors = {sensor};
        config.format = format;
        config.poll_interval = 1ms;
        driver = ts::makeTrackerOn("trakstar-usb", config, ts::usbMatch("", ""), device.opener());
        driver->start([this](const drivers::TrackerSample& s) { log.add(s); });
    }
    ~Tracker() { driver->stop(); }
    const drivers::DeviceHealth& health() const { return driver->health(); }
};

std::vector<std::string> poseLines(const std::vector<drivers::TrackerSample>& samples) {
    std::vector<std::string> out;
    for (const auto& s : samples)
        out.push_back(poseLine(0, s.position, s.orientation));
    return out;
}

std::vector<std::string> wantPoses(const std::string& capture_name) {
    auto lines = expected(capture_name);
    lines.pop_back(); // resyncs
    return lines;
}

} // namespace

TEST(TrakstarDriver, StartUpIsWrittenByteExactThenAddressedPolls) {
    Tracker t(0x21E2, "trakstar_angles.cap", ts::Format::PositionAngles, 2);
    ASSERT_TRUE(waitState(t.health(), DeviceState::Streaming, 4000ms)) << t.health().lastError();
    const std::vector<Bytes> want{{'P', 50, 1}, {'O', 3}, {0xF2, 'Y'}, {0xF2, 'L', 0x00, 0x00}};
    const auto writes = t.device.writesOf(1);
    ASSERT_GT(writes.size(), want.size());
    for (std::size_t i = 0; i < want.size(); ++i)
        EXPECT_EQ(writes[i], want[i]) << "write " << i;
    for (std::size_t i = want.size(); i < writes.size(); ++i)
        EXPECT_EQ(writes[i], (Bytes{0xF2, 'B'})) << "write " << i;
    for (const auto& w : t.device.writes())
        EXPECT_EQ(w.endpoint, 0x02);
}

TEST(TrakstarDriver, AnglesRecordsGiveTheCapturesPosesAndGarbageIsResynced) {
    Tracker t(0x21E2, "trakstar_angles.cap", ts::Format::PositionAngles, 1);
    ASSERT_TRUE(waitState(t.health(), DeviceState::Streaming, 4000ms)) << t.health().lastError();
    const auto want = wantPoses("trakstar_angles.cap");
    ASSERT_TRUE(waitFor([&] { return t.log.size() >= 2 * want.size() + 2; }, 8000ms));
    expectCycle(poseLines(t.log.all()), want);
    EXPECT_GE(t.health().counters().resyncs, 1u);
    EXPECT_EQ(t.health().counters().errors, 0u);
}

TEST(TrakstarDriver, MatrixRecordsOfAnOlderUnitGiveTheCapturesPoses) {
    Tracker t(0x04B4, "trakstar_matrix.cap", ts::Format::PositionMatrix, 1);
    ASSERT_TRUE(waitState(t.health(), DeviceState::Streaming, 4000ms)) << t.health().lastError();
    EXPECT_EQ(t.device.writesOf(1)[2], (Bytes{0xF1, 'Z'}));
    const auto want = wantPoses("trakstar_matrix.cap");
    ASSERT_TRUE(waitFor([&] { return t.log.size() >= 2 * want.size() + 2; }, 8000ms));
    expectCycle(poseLines(t.log.all()), want);
}

TEST(TrakstarDriver, PositionScalingOneDoublesTheRange) {
    Tracker t(0x21E2, "trakstar_angles.cap", ts::Format::PositionAngles, 1, 1);
    ASSERT_TRUE(waitFor([&] { return t.log.size() >= 3; }, 4000ms)) << t.health().lastError();
    // The capture's first pose has x = 0.449945 m at the 36 in range.
    bool doubled = false;
    for (const auto& s : t.log.all())
        doubled = doubled || std::abs(s.position[0] - 2 * 0.449945) < 1e-5;
    EXPECT_TRUE(doubled);
}

TEST(TrakstarDriver, UnplugIsLostWithin100msAndReplugStreamsWithinOneSecond) {
    Tracker t(0x21E2, "trakstar_angles.cap", ts::Format::PositionAngles, 1);
    ASSERT_TRUE(waitState(t.health(), DeviceState::Streaming, 4000ms)) << t.health().lastError();
    checkUnplugReplug(t.device, t.health());
}

namespace {

// A trakSTAR that answers every B of sensor 1 with the same 12 bytes, and whose IN endpoint
// may be left halted before the driver first opens it.
struct OneReplyTracker {
    fake::FakeUsbDevice device{{0x21E2, 0x1005, "fake trakSTAR"},
                               {{0x02, TransferType::Bulk}, {0x86, TransferType::Bulk}}};
    std::unique_ptr<drivers::TrackerDriver> driver;
    SampleLog<drivers::TrackerSample> log;
    std::mutex mutex;
    std::vector<std::string> states;

    OneReplyTracker(const Bytes& reply, bool halted) {
        device.setResponder([reply](fake::FakeUsbDevice& d, std::span<const std::uint8_t> w) {
            const Bytes cmd(w.begin(), w.end());
            if (cmd == Bytes{'O', 3})
                d.reply(0x86, Bytes{0, 0});
            else if (cmd == Bytes{0xF1, 'B'})
                d.reply(0x86, reply);
        });
        if (halted)
            device.halt(0x86);
        ts::LinkConfig config;
        config.poll_interval = 1ms;
        driver = ts::makeTrackerOn("trakstar-usb", config, ts::usbMatch("", ""), device.opener());
        driver->setListener([this](const drivers::DeviceEvent& e) {
            std::lock_guard lock(mutex);
            if (e.kind == drivers::DeviceEvent::Kind::State)
                states.push_back(e.message);
        });
        driver->start([this](const drivers::TrackerSample& s) { log.add(s); });
    }
    ~OneReplyTracker() { driver->stop(); }
};

// x = 8192 counts (9 in at the 36 in range), the rest 0: PointATC3DG's word coding (low 7
// bits, then high 7 bits, << 2), and no byte with bit 7 set.
const Bytes kUnphasedReply{0x00, 0x10, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0};

} // namespace

// B replies of 12 bytes with no phasing bit (PointATC3DG masks the bit and takes each reply
// by its length): the poses come, and the Streaming message says how they were framed.
TEST(TrakstarDriver, RepliesWithoutThePhasingBitStream) {
    OneReplyTracker t(kUnphasedReply, false);
    ASSERT_TRUE(waitFor([&] { return t.log.size() >= 5; }, 4000ms))
        << t.driver->health().lastError();
    for (const auto& s : t.log.all())
        EXPECT_NEAR(s.position[0], 9 * 0.0254, 1e-12);
    EXPECT_EQ(t.driver->health().counters().resyncs, 0u);
    std::lock_guard lock(t.mutex);
    EXPECT_TRUE(std::any_of(t.states.begin(), t.states.end(), [](const std::string& m) {
        return m.find("no phasing bit: framed by their length (12 bytes a reply)") !=
               std::string::npos;
    }));
}

// Another program left the IN endpoint halted: no reply comes until the halt is cleared,
// which the driver does at every open, on the IN endpoint, as PointATC3DG does.
TEST(TrakstarDriver, AHaltLeftOnTheInEndpointIsClearedAtOpen) {
    Bytes phased = kUnphasedReply;
    phased[0] |= 0x80; // the phasing bit: framing is not what this test is about
    OneReplyTracker t(phased, true);
    ASSERT_TRUE(waitState(t.driver->health(), DeviceState::Streaming, 4000ms))
        << t.driver->health().lastError();
    const auto cleared = t.device.clearedHalts();
    ASSERT_FALSE(cleared.empty());
    EXPECT_EQ(cleared.front(), 0x86);
}

// Two hands on one trakSTAR: ports 1 and 2 polled in turn through one connection, each
// reply the asked sensor's (point mode answers the address asked); port 3 has nothing
// plugged in: asked, then resting, while 1 and 2 go on.
TEST(TrakstarDriver, SensorsOfOneUnitArePolledInTurnEachReplyTheAskedSensors) {
    fake::FakeUsbDevice device({0x21E2, 0x1005, "fake trakSTAR"},
                               {{0x02, TransferType::Bulk}, {0x86, TransferType::Bulk}});
    Bytes nine_in = kUnphasedReply, four_and_a_half_in = kUnphasedReply;
    nine_in[0] |= 0x80;
    four_and_a_half_in[0] |= 0x80;
    four_and_a_half_in[1] = 0x08; // x = 4096 counts
    device.setResponder([=](fake::FakeUsbDevice& d, std::span<const std::uint8_t> w) {
        const Bytes cmd(w.begin(), w.end());
        if (cmd == Bytes{'O', 3})
            d.reply(0x86, Bytes{0, 0});
        else if (cmd == Bytes{0xF1, 'B'})
            d.reply(0x86, nine_in);
        else if (cmd == Bytes{0xF2, 'B'})
            d.reply(0x86, four_and_a_half_in);
    });
    int opened = 0;
    std::vector<drivers::SensorRequest> requests;
    for (const char* spec : {"trakstar-usb?sensor=2", "trakstar-usb?sensor=3", "trakstar-usb"})
        requests.push_back(
            {ts::claimSensor(spec), [&](const std::string& s, std::span<const int> sensors) {
                 ++opened;
                 ts::LinkConfig config;
                 config.sensors.assign(sensors.begin(), sensors.end());
                 config.poll_interval = 1ms;
                 return ts::makeTrackerOn(s, config, ts::usbMatch("", ""), device.opener());
             }});
    auto trackers = drivers::openSharedTrackers(std::move(requests));
    EXPECT_EQ(opened, 1);
    SampleLog<drivers::TrackerSample> logs[3];
    for (std::size_t i = 0; i < 3; ++i)
        trackers[i]->start([&logs, i](const drivers::TrackerSample& s) { logs[i].add(s); });
    ASSERT_TRUE(waitFor([&] { return logs[0].size() >= 20 && logs[2].size() >= 20; }, 4000ms))
        << trackers[0]->health().lastError();
    for (auto& t : trackers)
        t->stop();
    EXPECT_EQ(device.connections(), 1);
    const auto writes = device.writesOf(1);
    for (std::uint8_t address : {0xF1, 0xF2, 0xF3}) // every port configured at start-up
        EXPECT_NE(std::find(writes.begin(), writes.end(), Bytes{address, 'Y'}), writes.end());
    for (const auto& s : logs[0].all()) {
        EXPECT_EQ(s.sensor, 2);
        EXPECT_NEAR(s.position[0], 4.5 * 0.0254, 1e-12);
    }
    for (const auto& s : logs[2].all()) {
        EXPECT_EQ(s.sensor, 1);
        EXPECT_NEAR(s.position[0], 9 * 0.0254, 1e-12);
    }
    EXPECT_EQ(logs[1].size(), 0u);
}

// port= is bus-ports as libusb numbers a device ("1-2.3"): another text is a spec error.
TEST(TrakstarDriver, APortThatIsNotBusPortsIsASpecError) {
    EXPECT_NO_THROW(ts::makeTracker("trakstar-usb?port=2-1.4"));
    for (const char* port : {"abc", "1-", "1-2.", "usb1-2"}) {
        const std::string spec = std::string("trakstar-usb?sensor=2&port=") + port;
        try {
            ts::makeTracker(spec);
            ADD_FAILURE() << spec << " accepted";
        } catch (const drivers::SpecError& e) {
            EXPECT_EQ(e.key(), "port") << e.what();
            EXPECT_NE(std::string(e.what()).find("bus-ports"), std::string::npos) << e.what();
        }
    }
}
