// The real handd when its devices go away: handd-fake's ptys unplugged and replugged, and the
// USB/HID drivers with nothing plugged in; status, events and stale marks, then recovery.
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "tests/integration/device_session.hpp"

using handd::testing::DaemonProcess;
using handd::testing::FakeProcess;
using namespace handd::testing::devices;

namespace {

// Both ptys unplugged: the drivers' LOST reaches the status, the Events and the frames'
// stale marks, which keep the last values (`held`).
void expectLossReported(Session& s, FakeProcess& fake, const DaemonProcess& daemon,
                        const model::JointAngles& held) {
    const std::int64_t unplug_ns = monotonicNs();
    v1::Frame f;
    fake.send("unplug cyberglove");
    fake.send("unplug flock");
    v1::DeviceStatus glove, tracker;
    ASSERT_TRUE(s.waitDevice(
        v1::DEVICE_ROLE_GLOVE,
        [](const v1::DeviceStatus& d) { return d.state() == v1::DEVICE_STATE_LOST; }, glove))
        << glove.DebugString() << daemon.log();
    const std::int64_t glove_status_ns = monotonicNs();
    ASSERT_TRUE(s.waitDevice(
        v1::DEVICE_ROLE_TRACKER,
        [](const v1::DeviceStatus& d) { return d.state() == v1::DEVICE_STATE_LOST; }, tracker))
        << tracker.DebugString();
    EXPECT_FALSE(glove.connected());
    EXPECT_FALSE(tracker.connected());
    EXPECT_FALSE(glove.last_error().empty());
    // The drivers' own time of the change: a loss is noticed within 100 ms.
    EXPECT_LT(glove.state_since_ns() - unplug_ns, 100'000'000) << glove.DebugString();
    EXPECT_LT(tracker.state_since_ns() - unplug_ns, 100'000'000) << tracker.DebugString();
    std::printf("loss: glove driver %.1f ms, tracker driver %.1f ms after the unplug; glove in "
                "the status %.1f ms after\n",
                (glove.state_since_ns() - unplug_ns) / 1e6,
                (tracker.state_since_ns() - unplug_ns) / 1e6, (glove_status_ns - unplug_ns) / 1e6);

    v1::Event e;
    ASSERT_TRUE(s.waitEvent(v1::DEVICE_ROLE_GLOVE, v1::DEVICE_STATE_LOST, e));
    EXPECT_FALSE(e.device().connected());
    EXPECT_EQ(e.device().spec(), "cyberglove:" + fake.path("cyberglove"));
    ASSERT_TRUE(s.waitEvent(v1::DEVICE_ROLE_TRACKER, v1::DEVICE_STATE_LOST, e));
    // Frames go on, their samples marked stale (the last values, not frozen silently).
    ASSERT_TRUE(
        s.waitFrame([](const v1::Frame& x) { return x.glove().stale() && x.tracker().stale(); }, f))
        << describe(f);
    EXPECT_TRUE(anglesMatch(f, held)) << describe(f);

    // The status's sample age is the latest sample's as of the request, not as of the loop's
    // once-a-second snapshot: a device that has been silent 150 ms longer is 150 ms older, and
    // its sample count does not move.
    v1::DeviceStatus before = s.device(v1::DEVICE_ROLE_GLOVE);
    for (int i = 0; i < 3; ++i) {
        const std::int64_t asked_ns = monotonicNs();
        std::this_thread::sleep_for(std::chrono::milliseconds(150));
        const v1::DeviceStatus now = s.device(v1::DEVICE_ROLE_GLOVE);
        const std::int64_t waited_ns = monotonicNs() - asked_ns;
        EXPECT_GE(now.last_sample_age_ns() - before.last_sample_age_ns(), 140'000'000)
            << i << ": " << before.DebugString() << now.DebugString();
        EXPECT_LE(now.last_sample_age_ns() - before.last_sample_age_ns(), waited_ns + 200'000'000)
            << i << ": " << before.DebugString() << now.DebugString();
        EXPECT_EQ(now.samples(), before.samples());
        before = now;
    }
}

// Both ptys replugged: STREAMING again by itself, a reconnect counted, values flowing.
void expectRecovery(Session& s, FakeProcess& fake, const DaemonProcess& daemon,
                    std::vector<double> raw) {
    raw[3] = 200.0; // a value the glove sends only after the replug
    holdGlove(fake, "cyberglove", raw);
    const model::JointAngles after = expectedAngles(model::GloveLayout::CyberGlove22, raw);
    v1::DeviceStatus glove, tracker;
    v1::Event e;
    v1::Frame f;
    const std::int64_t replug_ns = monotonicNs();
    fake.send("replug cyberglove");
    fake.send("replug flock");
    ASSERT_TRUE(s.waitDevice(
        v1::DEVICE_ROLE_GLOVE,
        [](const v1::DeviceStatus& d) { return d.state() == v1::DEVICE_STATE_STREAMING; }, glove))
        << glove.DebugString() << daemon.log();
    ASSERT_TRUE(s.waitDevice(
        v1::DEVICE_ROLE_TRACKER,
        [](const v1::DeviceStatus& d) { return d.state() == v1::DEVICE_STATE_STREAMING; }, tracker))
        << tracker.DebugString() << daemon.log();
    EXPECT_TRUE(glove.connected());
    EXPECT_GE(glove.reconnects(), 1u);
    EXPECT_GE(tracker.reconnects(), 1u);
    EXPECT_LT(glove.state_since_ns() - replug_ns, 1'000'000'000) << glove.DebugString();
    EXPECT_LT(tracker.state_since_ns() - replug_ns, 1'000'000'000) << tracker.DebugString();
    std::printf("recovery: glove streaming %.1f ms, tracker %.1f ms after the replug\n",
                (glove.state_since_ns() - replug_ns) / 1e6,
                (tracker.state_since_ns() - replug_ns) / 1e6);
    ASSERT_TRUE(s.waitEvent(v1::DEVICE_ROLE_GLOVE, v1::DEVICE_STATE_STREAMING, e));
    EXPECT_TRUE(e.device().connected());
    ASSERT_TRUE(s.waitEvent(v1::DEVICE_ROLE_TRACKER, v1::DEVICE_STATE_STREAMING, e));
    EXPECT_TRUE(s.waitFrame(
        [&](const v1::Frame& x) {
            return !x.glove().stale() && !x.tracker().stale() && anglesMatch(x, after);
        },
        f))
        << describe(f);
}

// Unplugging both ptys and replugging them, reported and recovered from by themselves. The
// latencies are printed (the report quotes them).
TEST(Devices, UnplugAndReplugAreReportedAndRecovered) {
    FakeProcess fake(
        {"--cyberglove", "--flock", "--glove-motion", "still", "--tracker-motion", "still"});
    DaemonProcess daemon({"--glove", "cyberglove:" + fake.path("cyberglove"), "--tracker",
                          "flock:" + fake.path("flock") + "?reset=none"});
    Session s(daemon);
    const std::vector<double> raw(22, 120.0);
    holdGlove(fake, "cyberglove", raw);
    const model::JointAngles held = expectedAngles(model::GloveLayout::CyberGlove22, raw);
    v1::Frame f;
    ASSERT_TRUE(s.waitFrame(
        [&](const v1::Frame& x) {
            return !x.glove().stale() && !x.tracker().stale() && anglesMatch(x, held);
        },
        f))
        << describe(f) << "\n"
        << daemon.log();
    s.forgetEvents();
    ASSERT_NO_FATAL_FAILURE(expectLossReported(s, fake, daemon, held));
    expectRecovery(s, fake, daemon, raw);
}

// No USB or HID device here: handd starts, the device stays CONNECTING with the driver's
// error naming the device in the status, frames mark its samples stale, the other device
// streams. (A user sees it in handctl status and the log; the daemon keeps retrying.)
TEST(Devices, UsbDevicesWithNothingPluggedInAreConnectingWithAClearError) {
    struct Case {
        std::string glove, tracker, name;
        v1::DeviceRole role;
    };
    const std::vector<Case> cases{
        {"5dt-usb", "sim", "5DT Data Glove Ultra", v1::DEVICE_ROLE_GLOVE},
        {"sim", "liberty-usb?station=1", "Polhemus Liberty", v1::DEVICE_ROLE_TRACKER},
        {"sim", "patriot-usb?station=1", "Polhemus Patriot", v1::DEVICE_ROLE_TRACKER},
        {"sim", "trakstar-usb?sensor=1", "trakSTAR", v1::DEVICE_ROLE_TRACKER},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.glove + " " + c.tracker);
        DaemonProcess daemon({"--glove", c.glove, "--tracker", c.tracker});
        Session s(daemon);
        v1::DeviceStatus d;
        EXPECT_TRUE(s.waitDevice(
            c.role, [](const v1::DeviceStatus& x) { return !x.last_error().empty(); }, d))
            << d.DebugString();
        EXPECT_NE(d.state(), v1::DEVICE_STATE_STREAMING) << d.DebugString();
        EXPECT_FALSE(d.connected());
        EXPECT_NE(d.last_error().find(c.name), std::string::npos) << d.last_error();
        EXPECT_NE(d.last_error().find("plugged in"), std::string::npos) << d.last_error();
        v1::Frame f;
        const bool glove_missing = c.role == v1::DEVICE_ROLE_GLOVE;
        EXPECT_TRUE(s.waitFrame(
            [&](const v1::Frame& x) {
                return x.glove().stale() == glove_missing && x.tracker().stale() != glove_missing;
            },
            f))
            << describe(f);
    }
}

} // namespace
