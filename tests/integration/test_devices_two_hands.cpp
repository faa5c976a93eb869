// The real handd on handd-fake's two CyberGloves and a Flock of two birds: two [[hand]] tables
// share the Flock, each hand follows its own glove and its own bird.
#include <string>
#include <vector>

#include <sys/wait.h>

#include <gtest/gtest.h>

#include "tests/integration/device_session.hpp"

using handd::testing::DaemonProcess;
using handd::testing::FakeProcess;
using namespace handd::testing::devices;

namespace {

void holdBird(FakeProcess& fake, int bird, const model::Pose& p) {
    char line[256];
    std::snprintf(line, sizeof line, "flock pose %d %.6f %.6f %.6f %.9f %.9f %.9f %.9f", bird,
                  p.position.x, p.position.y, p.position.z, p.orientation.w, p.orientation.x,
                  p.orientation.y, p.orientation.z);
    fake.send(line);
}

// Two tables on the fake's devices: hand 0 on `glove0` and bird `bird0`, hand 1 on the others.
std::string tables(const FakeProcess& fake, const std::string& glove0, int bird0,
                   const std::string& glove1, int bird1) {
    auto table = [&](const char* side, const std::string& glove, int bird) {
        return std::string("[[hand]]\nside = \"") + side +
               "\"\nglove = \"cyberglove:" + fake.path(glove) +
               "\"\ntracker = \"flock:" + fake.path("flock") +
               "?birds=2&bird=" + std::to_string(bird) + "&reset=none\"\n" +
               "tracker_from_wrist = { position = [0.0, 0.0, 0.0] }\n";
    };
    return table("right", glove0, bird0) + table("left", glove1, bird1) +
           "[tracker]\nworld_from_transmitter = { position = [0.1, 0.2, 1.0], orientation = "
           "[0.7071067811865476, 0.0, 0.0, 0.7071067811865476] }\n";
}

bool handMatches(const v1::HandState& m, const model::JointAngles& angles,
                 const model::Pose& wrist) {
    v1::Frame as_frame;
    *as_frame.mutable_measured() = m;
    return anglesMatch(as_frame, angles) && poseMatches(m.world_from_wrist(), wrist);
}

struct Held {
    std::vector<double> raw;
    model::Pose bird;
};

const Held kFirst{std::vector<double>(22, 100.0),
                  {model::Vec3(0.30, -0.12, 0.21),
                   model::Quat(0.9659258262890683, 0.2588190451025207, 0.0, 0.0)}};
Held second() {
    Held h{std::vector<double>(22, 0.0),
           {model::Vec3(0.25, 0.15, 0.18), model::Quat(0.8660254037844387, 0.0, 0.5, 0.0)}};
    for (std::size_t i = 0; i < h.raw.size(); ++i)
        h.raw[i] = 150.0 + 2.0 * static_cast<double>(i);
    return h;
}

} // namespace

// Hand 0 follows glove 1 and bird 1 in the frames; the status has each hand's glove and
// bird streaming; hand 1 follows glove 2 and bird 2 in the frames' `hands`.
// Then the tables swapped: hand 0 on glove 2 and bird 2 follows them, and bird 2's path
// (moved) too: each hand's values come from the devices its own table names.
TEST(DevicesTwoHands, EachHandFollowsItsOwnGloveAndItsOwnBirdOfOneFlock) {
    FakeProcess fake({"--cyberglove", "--cybergloves=2", "--flock=2", "--glove-motion", "still",
                      "--tracker-motion", "still"});
    const Held b = second();
    holdGlove(fake, "cyberglove", kFirst.raw);
    holdGlove(fake, "cyberglove2", b.raw);
    fake.send("cyberglove2 hand left");
    holdBird(fake, 1, kFirst.bird);
    holdBird(fake, 2, b.bird);
    const auto layout = model::GloveLayout::CyberGlove22;
    const model::JointAngles angles0 = expectedAngles(layout, kFirst.raw);
    const model::JointAngles angles1 = expectedAngles(layout, b.raw);
    ASSERT_NE(angles0, angles1);
    const model::Pose wrist0 = transmitterPose() * kFirst.bird;
    const model::Pose wrist1 = transmitterPose() * b.bird;
    {
        DaemonProcess daemon(
            {"--config", writeConfig(fake.dir(), tables(fake, "cyberglove", 1, "cyberglove2", 2))});
        Session s(daemon);
        v1::Frame f;
        ASSERT_TRUE(s.waitFrame(
            [&](const v1::Frame& x) {
                return !x.glove().stale() && !x.tracker().stale() && anglesMatch(x, angles0) &&
                       poseMatches(x.measured().world_from_wrist(), wrist0);
            },
            f))
            << describe(f) << "\n"
            << daemon.log() << fake.log();
        ASSERT_EQ(f.hands_size(), 2) << "a two-hand daemon's frames carry both hands";
        EXPECT_TRUE(s.waitFrame(
            [&](const v1::Frame& x) {
                return x.hands_size() == 2 && !x.hands(1).glove().stale() &&
                       !x.hands(1).tracker().stale() &&
                       handMatches(x.hands(1).measured(), angles1, wrist1);
            },
            f))
            << f.hands(1).DebugString();
        // Four devices, each hand's glove then its bird, all streaming from their own specs.
        v1::Control c;
        c.mutable_status();
        handd::client::Client control;
        control.connect(daemon.unix());
        v1::ControlReply reply;
        for (int i = 0; i < 100; ++i) {
            reply = control.control(c);
            if (reply.status().devices_size() == 4 &&
                std::all_of(reply.status().devices().begin(), reply.status().devices().end(),
                            [](const v1::DeviceStatus& d) {
                                return d.state() == v1::DEVICE_STATE_STREAMING && d.samples() > 0;
                            }))
                break;
            std::this_thread::sleep_for(50ms);
        }
        ASSERT_EQ(reply.status().devices_size(), 4) << reply.DebugString();
        const auto& d = reply.status().devices();
        EXPECT_EQ(d[0].spec(), "cyberglove:" + fake.path("cyberglove"));
        EXPECT_EQ(d[1].spec(), "flock:" + fake.path("flock") + "?birds=2&bird=1&reset=none");
        EXPECT_EQ(d[2].spec(), "cyberglove:" + fake.path("cyberglove2"));
        EXPECT_EQ(d[3].spec(), "flock:" + fake.path("flock") + "?birds=2&bird=2&reset=none");
        for (const auto& device : d) {
            EXPECT_EQ(device.state(), v1::DEVICE_STATE_STREAMING) << device.DebugString();
            EXPECT_GT(device.samples(), 0u) << device.DebugString();
        }
        EXPECT_EQ(d[1].reconnects(), d[3].reconnects()) << "one Flock, one link";
    }
    // Swapped: hand 0 is glove 2 on bird 2 now.
    DaemonProcess daemon(
        {"--config", writeConfig(fake.dir(), tables(fake, "cyberglove2", 2, "cyberglove", 1))});
    Session s(daemon);
    v1::Frame f;
    ASSERT_TRUE(s.waitFrame(
        [&](const v1::Frame& x) {
            return !x.glove().stale() && !x.tracker().stale() && anglesMatch(x, angles1) &&
                   poseMatches(x.measured().world_from_wrist(), wrist1);
        },
        f))
        << describe(f) << "\n"
        << daemon.log() << fake.log();
    // Bird 2 moves, bird 1 moves elsewhere: hand 0 follows bird 2 alone.
    const model::Pose moved{model::Vec3(0.20, 0.05, 0.30), b.bird.orientation};
    holdBird(fake, 2, moved);
    holdBird(fake, 1, model::Pose{model::Vec3(0.40, -0.20, 0.10), kFirst.bird.orientation});
    EXPECT_TRUE(s.waitFrame(
        [&](const v1::Frame& x) {
            return anglesMatch(x, angles1) &&
                   poseMatches(x.measured().world_from_wrist(), transmitterPose() * moved);
        },
        f))
        << describe(f);
}

// A glove that reports the other side than its table is on the wrong hand: the daemon says so
// naming both and keeps the table's side; two tables on one glove never start (exit 2).
TEST(DevicesTwoHands, AGloveOfTheOtherSideIsNamedAndOneGloveForTwoHandsRefused) {
    FakeProcess fake({"--cyberglove", "--cybergloves=2", "--flock=2", "--glove-motion", "still",
                      "--tracker-motion", "still"});
    fake.send("cyberglove2 hand right"); // hand 1's table says left
    {
        DaemonProcess daemon(
            {"--config", writeConfig(fake.dir(), tables(fake, "cyberglove", 1, "cyberglove2", 2))});
        const std::string want = "hand 1: its glove reports a right hand, but " + fake.dir() +
                                 "/handd.toml: hand[1].side says left: the model keeps left";
        bool said = false;
        for (int i = 0; i < 100 && !said; ++i) {
            std::this_thread::sleep_for(100ms);
            said = daemon.log().find(want) != std::string::npos;
        }
        EXPECT_TRUE(said) << daemon.log();
        handd::client::Client c;
        c.connect(daemon.unix());
        EXPECT_EQ(c.welcome().hand().side(), v1::HAND_SIDE_RIGHT) << "hand 0 is the right";
    }
    const std::string config =
        writeConfig(fake.dir(), tables(fake, "cyberglove", 1, "cyberglove", 2));
    int status = -1;
    const std::string out = handd::testing::runCommand(
        std::string(HANDD_BIN) + " --config " + config + " --duration 1 2>&1", status);
    EXPECT_EQ(WIFEXITED(status) ? WEXITSTATUS(status) : -1, 2) << out;
    EXPECT_NE(out.find(config + ": hand[1].glove and " + config +
                       ": hand[0].glove: \"cyberglove:" + fake.path("cyberglove") + "\" and " +
                       "\"cyberglove:" + fake.path("cyberglove") + "\" name one glove"),
              std::string::npos)
        << out;
}
