// The layer through the real OpenXR loader, with the core validation layer above it, against the
// test runtime and a real handd: joints in the requested spaces and times, device health, and a
// layer that stays out of the way when handd is not there.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "handd/client.hpp"
#include "handd/hands.hpp"
#include "handd/subscriptions.hpp"
#include "tests/integration/daemon_process.hpp"
#include "tests/integration/fake_process.hpp"
#include "tests/openxr/xr_app_process.hpp"

namespace {

using namespace handd;
using namespace handd::openxr::test;
using Clock = std::chrono::steady_clock;

constexpr XrSpaceLocationFlags kValid =
    XR_SPACE_LOCATION_POSITION_VALID_BIT | XR_SPACE_LOCATION_ORIENTATION_VALID_BIT;
constexpr XrSpaceLocationFlags kAll =
    kValid | XR_SPACE_LOCATION_POSITION_TRACKED_BIT | XR_SPACE_LOCATION_ORIENTATION_TRACKED_BIT;

// The calibration the tests' config gives: handd's scene from the stage.
const Rigid kWorldFromStage{glm::angleAxis(0.7, glm::normalize(glm::dvec3(0.3, 1.0, 0.2))),
                            glm::dvec3(0.3, -0.2, 0.5)};

std::string writeConfig(const std::string& dir, const std::string& endpoint,
                        int tracker_lost_after_ms = 500) {
    const std::string path = dir + "/openxr-layer.toml";
    std::FILE* f = std::fopen(path.c_str(), "w");
    const glm::dquat& q = kWorldFromStage.rotation;
    const glm::dvec3& p = kWorldFromStage.translation;
    std::fprintf(f,
                 "endpoint = \"%s\"\ntracker_lost_after_ms = %d\n[world_from_stage]\n"
                 "position = [%.17g, %.17g, %.17g]\norientation = [%.17g, %.17g, %.17g, %.17g]\n",
                 endpoint.c_str(), tracker_lost_after_ms, p.x, p.y, p.z, q.x, q.y, q.z, q.w);
    std::fclose(f);
    return path;
}

// The largest difference between what the layer located and handd's joints of `hand`
// placed as the calibration and the runtime say (base_from_stage at `time`).
double difference(XrAppProcess& app, const std::string& base, XrTime time,
                  const google::protobuf::RepeatedPtrField<v1::JointPose>& joints,
                  const Located& located) {
    const Rigid base_from_world =
        app.locateSpace("stage", base, time).then(kWorldFromStage.inverse());
    double worst = 0.0;
    for (int j = 0; j < XR_HAND_JOINT_COUNT_EXT; ++j) {
        const v1::Pose& pose = joints[j].pose();
        const Rigid world_from_joint{
            glm::dquat(pose.orientation().w(), pose.orientation().x(), pose.orientation().y(),
                       pose.orientation().z()),
            glm::dvec3(pose.position().x(), pose.position().y(), pose.position().z())};
        const Rigid expected = base_from_world.then(world_from_joint);
        const Rigid got = fromXr(located.joints[static_cast<std::size_t>(j)].pose);
        worst = std::max(worst, glm::length(expected.translation - got.translation));
        const glm::dquat e = glm::normalize(expected.rotation);
        const double dq =
            std::min(glm::length(glm::dvec4(e.x - got.rotation.x, e.y - got.rotation.y,
                                            e.z - got.rotation.z, e.w - got.rotation.w)),
                     glm::length(glm::dvec4(e.x + got.rotation.x, e.y + got.rotation.y,
                                            e.z + got.rotation.z, e.w + got.rotation.w)));
        worst = std::max(worst, dq);
        worst = std::max(worst, std::abs(joints[j].radius() -
                                         located.joints[static_cast<std::size_t>(j)].radius));
    }
    return worst;
}

XrHandEXT xrHand(v1::HandSide side) {
    return side == v1::HAND_SIDE_LEFT ? XR_HAND_LEFT_EXT : XR_HAND_RIGHT_EXT;
}

const google::protobuf::RepeatedPtrField<v1::JointPose>& joints(const v1::Frame& f, int h,
                                                                const v1::Welcome& w) {
    return client::frameHand(f, h, w).openxrJoints();
}

// How far apart two frames' joints of hand h are (positions).
double moved(const v1::Frame& a, const v1::Frame& b, int h, const v1::Welcome& w) {
    double most = 0.0;
    for (int j = 0; j < XR_HAND_JOINT_COUNT_EXT; ++j) {
        const v1::Vec3& p = joints(a, h, w)[j].pose().position();
        const v1::Vec3& q = joints(b, h, w)[j].pose().position();
        most = std::max(most, std::abs(p.x() - q.x()) + std::abs(p.y() - q.y()) +
                                  std::abs(p.z() - q.z()));
    }
    return most;
}

template <typename F>
bool waitFor(F&& done, std::chrono::seconds timeout = std::chrono::seconds(15)) {
    const auto deadline = Clock::now() + timeout;
    while (Clock::now() < deadline) {
        if (done())
            return true;
        std::this_thread::sleep_for(std::chrono::microseconds(500));
    }
    return false;
}

std::string flagsOf(const Located& l) {
    std::string s = l.active ? "active:" : "inactive:";
    for (const XrHandJointLocationEXT& j : l.joints)
        s += " " + std::to_string(j.locationFlags);
    return s;
}

std::int64_t monotonicNow() {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch())
        .count();
}

// One try of the layer against handd's frames, at a time `lead` from now: the test reads
// handd's frames (a connection of its own) until it has those around that time, then locates
// both hands in every space at it: they must be the frame nearest the time, placed; and
// between that frame and the next, each at the time nearer it. false (with `why`) when they
// are not: on a loaded host the test's connection may start after the time, or the layer's
// reader be behind; the flags fail the test.
bool tryAt(XrAppProcess& app, const std::string& endpoint, std::chrono::milliseconds lead,
           std::string& why) {
    const std::int64_t t_ns =
        monotonicNow() + std::chrono::duration_cast<std::chrono::nanoseconds>(lead).count();
    std::map<std::uint64_t, v1::Frame> frames; // by seq
    client::Client c;
    client::Options options;
    options.subscription = client::everyFrameSubscription({v1::CONTENT_OPENXR_JOINTS});
    options.complete_objects = false;
    c.connect(endpoint, options);
    v1::ServerMessage m;
    while (frames.empty() || frames.rbegin()->second.tick_monotonic_ns() <= t_ns + 2'000'000) {
        if (!c.next(m, std::chrono::milliseconds(5000)))
            throw std::runtime_error("no frame from handd");
        if (m.has_frame())
            frames[m.frame().seq()] = m.frame();
    }
    const v1::Welcome welcome = c.welcome();
    c.close();
    const v1::Frame* a = nullptr;
    for (const auto& [seq, f] : frames)
        if (a == nullptr ||
            std::llabs(f.tick_monotonic_ns() - t_ns) < std::llabs(a->tick_monotonic_ns() - t_ns))
            a = &f;
    if (!frames.count(a->seq() - 1) || !frames.count(a->seq() + 1)) {
        why = "the test has no frames before or after seq " + std::to_string(a->seq());
        return false;
    }
    const v1::Frame& b = frames[a->seq() + 1];
    const XrTime t = app.xrTime(t_ns);
    const char* bases[] = {"local", "view", "stage"};
    for (int h = 0; h < client::handCount(*a); ++h) {
        const XrHandEXT hand = xrHand(client::frameHand(*a, h, welcome).side());
        for (const char* base : bases) {
            Located l;
            EXPECT_EQ(app.locate(hand, base, t, l), XR_SUCCESS);
            const double d = difference(app, base, t, joints(*a, h, welcome), l);
            if (d > 1e-6) {
                why = "seq " + std::to_string(a->seq()) + " hand " + std::to_string(h) + " " +
                      base + ": " + std::to_string(d) + " " + flagsOf(l);
                return false;
            }
            EXPECT_TRUE(l.active);
            for (const XrHandJointLocationEXT& j : l.joints)
                EXPECT_EQ(j.locationFlags, kAll) << flagsOf(l);
            // Between a and the next frame, the nearer one, told apart where the hand moved.
            if (moved(*a, b, h, welcome) <= 1e-5)
                continue;
            const XrTime ta = app.xrTime(a->tick_monotonic_ns());
            const XrTime tb = app.xrTime(b.tick_monotonic_ns());
            const XrTime early = ta + (tb - ta) * 4 / 10, late = ta + (tb - ta) * 6 / 10;
            Located e, z;
            EXPECT_EQ(app.locate(hand, base, early, e), XR_SUCCESS);
            EXPECT_EQ(app.locate(hand, base, late, z), XR_SUCCESS);
            const double de = difference(app, base, early, joints(*a, h, welcome), e);
            const double dz = difference(app, base, late, joints(b, h, welcome), z);
            if (de > 1e-6 || dz > 1e-6) {
                why = "between seq " + std::to_string(a->seq()) +
                      " and the next: " + std::to_string(de) + " " + std::to_string(dz);
                return false;
            }
        }
    }
    return true;
}

TEST(OpenXrLayer, JointsAreHanddsFramesInTheRequestedSpaceAtTheRequestedTime) {
    handd::testing::DaemonProcess daemon(
        {"--glove", "sim:hand-over", "--tracker", "sim:hand-over"});
    const std::string report = daemon.dir() + "/validation.txt";
    useTestRuntime(writeConfig(daemon.dir(), daemon.unix()), report);
    {
        XrAppProcess app;
        EXPECT_TRUE(app.supportsHandTracking());
        // Until the layer has frames (its reader connects on its own thread).
        Located l;
        ASSERT_TRUE(waitFor([&] {
            return app.locate(XR_HAND_RIGHT_EXT, "local", app.now(), l) == XR_SUCCESS && l.active;
        })) << flagsOf(l);
        // Times further ahead on each try, for a loaded host.
        int passed = 0;
        std::string why;
        for (int lead_ms : {30, 30, 60, 60, 120, 120, 250, 250}) {
            if (tryAt(app, daemon.unix(), std::chrono::milliseconds(lead_ms), why) && ++passed == 2)
                break;
            if (!why.empty())
                std::printf("%d ms ahead: %s\n", lead_ms, why.c_str());
            why.clear();
        }
        EXPECT_EQ(passed, 2) << why;
        EXPECT_EQ(app.finish(), 0);
    }
    EXPECT_EQ(validationReport(report), "");
}

// The flags of each joint: tracked or only valid, as the devices are.
bool flagsAre(const Located& l, XrSpaceLocationFlags wrist, XrSpaceLocationFlags fingers) {
    if (!l.active)
        return false;
    for (int j = 0; j < XR_HAND_JOINT_COUNT_EXT; ++j) {
        const bool is_wrist = j == XR_HAND_JOINT_PALM_EXT || j == XR_HAND_JOINT_WRIST_EXT;
        if (l.joints[static_cast<std::size_t>(j)].locationFlags != (is_wrist ? wrist : fingers))
            return false;
    }
    return true;
}

bool inactive(const Located& l) {
    if (l.active)
        return false;
    for (const XrHandJointLocationEXT& j : l.joints)
        if (j.locationFlags != 0)
            return false;
    return true;
}

TEST(OpenXrLayer, StaleAndLostDevicesClearTheirFlags) {
    handd::testing::FakeProcess fake(
        {"--cyberglove", "--flock", "--glove-motion", "still", "--tracker-motion", "still"});
    handd::testing::DaemonProcess daemon({"--glove", "cyberglove:" + fake.path("cyberglove"),
                                          "--tracker", "flock:" + fake.path("flock")});
    const std::string report = daemon.dir() + "/validation.txt";
    // Lost long after stale, so that the stale state is seen on a loaded host.
    useTestRuntime(writeConfig(daemon.dir(), daemon.unix(), 1500), report);
    {
        XrAppProcess app;
        Located l;
        std::string seen; // the states the hand went through, for a failure's message
        auto now = [&](XrHandEXT hand) {
            EXPECT_EQ(app.locate(hand, "local", app.now(), l), XR_SUCCESS);
            const std::string state = flagsOf(l).substr(0, 20);
            if (seen.size() < 2000 &&
                seen.find(state, seen.size() > 40 ? seen.size() - 40 : 0) == std::string::npos)
                seen += " | " + state;
            return l;
        };
        ASSERT_TRUE(waitFor([&] { return flagsAre(now(XR_HAND_RIGHT_EXT), kAll, kAll); }))
            << flagsOf(l) << daemon.log();
        // handd drives the right hand alone.
        EXPECT_TRUE(inactive(now(XR_HAND_LEFT_EXT))) << flagsOf(l);

        fake.send("unplug cyberglove");
        ASSERT_TRUE(waitFor([&] { return flagsAre(now(XR_HAND_RIGHT_EXT), kAll, kValid); }))
            << "glove stale: fingers valid, not tracked; " << flagsOf(l);
        fake.send("replug cyberglove");
        ASSERT_TRUE(waitFor([&] { return flagsAre(now(XR_HAND_RIGHT_EXT), kAll, kAll); }))
            << flagsOf(l);

        fake.send("unplug flock");
        ASSERT_TRUE(waitFor([&] { return flagsAre(now(XR_HAND_RIGHT_EXT), kValid, kValid); }))
            << "tracker stale: every joint valid, none tracked; " << flagsOf(l) << "; seen" << seen;
        ASSERT_TRUE(waitFor([&] { return inactive(now(XR_HAND_RIGHT_EXT)); }))
            << "tracker lost: inactive; " << flagsOf(l);
        fake.send("replug flock");
        ASSERT_TRUE(waitFor([&] { return flagsAre(now(XR_HAND_RIGHT_EXT), kAll, kAll); }))
            << flagsOf(l);
        EXPECT_EQ(app.finish(), 0);
    }
    EXPECT_EQ(validationReport(report), "");
}

// XrHandJointLocationsEXT: isActive false when "the application lost input focus". The same
// daemon's hand: active only in the session that is FOCUSED, as the application polled its
// state; a session never begun, and one on its way to STOPPING, get none (every flag cleared).
TEST(OpenXrLayer, OnlyAFocusedSessionGetsTheHand) {
    handd::testing::DaemonProcess daemon;
    const std::string report = daemon.dir() + "/validation.txt";
    useTestRuntime(writeConfig(daemon.dir(), daemon.unix()), report);
    {
        XrAppProcess focused;
        ASSERT_EQ(focused.sessionState(), XR_SESSION_STATE_FOCUSED);
        Located l;
        ASSERT_TRUE(waitFor([&] {
            return focused.locate(XR_HAND_RIGHT_EXT, "local", focused.now(), l) == XR_SUCCESS &&
                   l.active;
        })) << flagsOf(l);

        // Never begun: IDLE, its events unpolled. Given the time its reader has had to get
        // frames (the focused one's got them), an active hand would be one by now.
        XrAppProcess unbegun(true, true, false);
        ASSERT_EQ(unbegun.sessionState(), XR_SESSION_STATE_READY); // polled now, not begun
        for (int i = 0; i < 20; ++i) {
            ASSERT_EQ(unbegun.locate(XR_HAND_RIGHT_EXT, "local", unbegun.now(), l), XR_SUCCESS);
            EXPECT_TRUE(inactive(l)) << i << ": " << flagsOf(l);
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
        }
        // The same layer code gives the hand once the state is FOCUSED: the focused app still
        // has it, and loses it when its session stops.
        ASSERT_EQ(focused.locate(XR_HAND_RIGHT_EXT, "local", focused.now(), l), XR_SUCCESS);
        EXPECT_TRUE(l.active) << flagsOf(l);
        ASSERT_EQ(focused.requestExit(), XR_SESSION_STATE_STOPPING);
        ASSERT_EQ(focused.locate(XR_HAND_RIGHT_EXT, "local", focused.now(), l), XR_SUCCESS);
        EXPECT_TRUE(inactive(l)) << flagsOf(l);
        EXPECT_EQ(unbegun.finish(), 0);
        EXPECT_EQ(focused.finish(), 0);
    }
    EXPECT_EQ(validationReport(report), "");
}

// Most applications do not enable XR_KHR_convert_timespec_time: the layer enables it below
// itself, so a time 10 s ago (converted, far from every frame) is inactive and now is active;
// converting nothing (the time of the call for every time) would make both active.
TEST(OpenXrLayer, ConvertsTimesWhenTheApplicationDidNotAskForTheConversion) {
    handd::testing::DaemonProcess daemon;
    const std::string report = daemon.dir() + "/validation.txt";
    useTestRuntime(writeConfig(daemon.dir(), daemon.unix()), report);
    {
        XrAppProcess app(true, false);
        Located l;
        ASSERT_TRUE(waitFor([&] {
            return app.locate(XR_HAND_RIGHT_EXT, "local", app.now(), l) == XR_SUCCESS && l.active;
        })) << flagsOf(l);
        const XrTime past = app.now() - 10'000'000'000;
        ASSERT_EQ(app.locate(XR_HAND_RIGHT_EXT, "local", past, l), XR_SUCCESS);
        EXPECT_TRUE(inactive(l)) << flagsOf(l);
        EXPECT_EQ(app.finish(), 0);
    }
    EXPECT_EQ(validationReport(report), "");
}

// baseSpace is checked whether or not the hand is active: here neither is (no handd), and the
// validation layer is left out, since it would refuse the handles before the layer saw them.
TEST(OpenXrLayer, RejectsAnInvalidBaseSpaceWhileTheHandIsInactive) {
    char tmpl[] = "/tmp/handd_openxr_XXXXXX";
    ASSERT_NE(mkdtemp(tmpl), nullptr);
    const std::string dir = tmpl;
    useTestRuntime(writeConfig(dir, "unix:" + dir + "/no-handd.sock"), dir + "/validation.txt");
    setenv("XR_ENABLE_API_LAYERS", "XR_APILAYER_handd_hand_tracking", 1);
    {
        XrAppProcess app;
        for (XrHandEXT hand : {XR_HAND_LEFT_EXT, XR_HAND_RIGHT_EXT}) {
            Located l;
            ASSERT_EQ(app.locate(hand, "local", app.now(), l), XR_SUCCESS);
            EXPECT_TRUE(inactive(l)) << flagsOf(l);
            EXPECT_EQ(app.locate(hand, "null", app.now(), l), XR_ERROR_HANDLE_INVALID);
            EXPECT_EQ(app.locate(hand, "garbage", app.now(), l), XR_ERROR_HANDLE_INVALID);
        }
        EXPECT_EQ(app.finish(), 0);
    }
    std::filesystem::remove_all(dir);
}

TEST(OpenXrLayer, StaysOutOfTheWayWithoutHandd) {
    char tmpl[] = "/tmp/handd_openxr_XXXXXX";
    ASSERT_NE(mkdtemp(tmpl), nullptr);
    const std::string dir = tmpl;
    const std::string report = dir + "/validation.txt";
    useTestRuntime(writeConfig(dir, "unix:" + dir + "/no-handd.sock"), report);
    {
        // Supported (handd may come later), but neither hand is active.
        XrAppProcess app;
        EXPECT_TRUE(app.supportsHandTracking());
        for (XrHandEXT hand : {XR_HAND_LEFT_EXT, XR_HAND_RIGHT_EXT}) {
            for (const char* base : {"local", "view"}) {
                Located l;
                ASSERT_EQ(app.locate(hand, base, app.now(), l), XR_SUCCESS);
                EXPECT_TRUE(inactive(l)) << flagsOf(l);
            }
        }
        EXPECT_EQ(app.finish(), 0);
    }
    {
        // An application that does not ask for hands: the layer passes everything on.
        XrAppProcess app(false);
        EXPECT_FALSE(app.supportsHandTracking());
        EXPECT_EQ(app.procAddr("xrLocateSpace"), XR_SUCCESS);
        EXPECT_EQ(app.finish(), 0);
    }
    EXPECT_EQ(validationReport(report), "");
    std::filesystem::remove_all(dir);
}

} // namespace
