// The runtime on two hands: each steps from its own glove and tracker, with its own calibration,
// placement and mounting; the status names four devices in hand order.
// links: handd_runtime handd_sim handd_recording_input
#include <chrono>
#include <cmath>
#include <filesystem>
#include <mutex>
#include <thread>

#include <gtest/gtest.h>

#include "daemon/runtime/runtime.hpp"
#include "daemon/sim/scenario.hpp"
#include "recording/input/input_recording.hpp"
#include "tests/unit/runtime/held_devices.hpp"

using namespace handd;
using namespace std::chrono_literals;
using handd::testing::HeldGlove;
using handd::testing::HeldTracker;

namespace {

std::vector<double> channels(double base) {
    std::vector<double> out(22);
    for (std::size_t i = 0; i < out.size(); ++i)
        out[i] = base + 3.0 * static_cast<double>(i);
    return out;
}

struct TwoHands {
    std::vector<double> raw0 = channels(90.0), raw1 = channels(140.0);
    model::Pose tracker0{model::Vec3(0.10, 0.02, 0.30), model::Quat(1.0, 0.0, 0.0, 0.0)};
    model::Pose tracker1{model::Vec3(-0.20, 0.05, 0.25),
                         model::Quat(std::sqrt(0.5), 0.0, 0.0, std::sqrt(0.5))};
    runtime::RuntimeConfig config;

    TwoHands() {
        config.rate_hz = 500.0;
        config.realtime_priority = 0;
        config.model.hand_count = 2;
        config.model.hands[0] = model::HandGeometry::defaults(false, model::Side::Right);
        config.model.hands[1] = model::HandGeometry::defaults(false, model::Side::Left);
        config.model.hands[1].tracker_from_wrist.position = model::Vec3(0.0, -0.05, 0.01);
        // Hand 1's calibration doubles the default gains, its transmitter stands 1 m up.
        model::Calibration doubled = model::Calibration::defaults(model::GloveLayout::CyberGlove22);
        for (double& g : doubled.gain)
            g *= 2.0;
        config.calibrations[1] = doubled;
        config.tracker_placements[1].world_from_transmitter.position = model::Vec3(0.0, 0.0, 1.0);
    }

    std::unique_ptr<runtime::Runtime> make() const {
        std::vector<runtime::HandDevices> hands(2);
        hands[0].glove = std::make_unique<HeldGlove>("glove-a", raw0);
        hands[0].tracker = std::make_unique<HeldTracker>("tracker-a", tracker0);
        hands[1].glove = std::make_unique<HeldGlove>("glove-b", raw1);
        hands[1].tracker = std::make_unique<HeldTracker>("tracker-b", tracker1);
        return std::make_unique<runtime::Runtime>(config, std::move(hands));
    }
};

bool near(const model::Vec3& a, const model::Vec3& b) {
    return glm::length(a - b) < 1e-12;
}

} // namespace

TEST(RuntimeHands, EachHandFollowsItsOwnGloveAndTracker) {
    TwoHands setup;
    auto rt = setup.make();
    std::mutex m;
    model::TickResult last;
    runtime::TickInputs last_in;
    rt->setTickObserver([&](const model::TickResult& r, const runtime::TickInputs& in) {
        std::lock_guard lock(m);
        last = r;
        last_in = in;
    });
    rt->start();
    for (int i = 0; i < 200; ++i) {
        std::this_thread::sleep_for(10ms);
        std::lock_guard lock(m);
        if (last_in.hands[0].glove.seq > 2 && last_in.hands[1].glove.seq > 2 &&
            last_in.hands[0].tracker.seq > 2 && last_in.hands[1].tracker.seq > 2)
            break;
    }
    // The status's counts are its snapshot's, the first after 100 ms.
    v1::Control status;
    status.mutable_status();
    v1::ControlReply reply;
    for (int i = 0; i < 200; ++i) {
        reply = rt->control(status);
        if (reply.status().devices_size() == 4 && reply.status().devices(3).samples() > 0)
            break;
        std::this_thread::sleep_for(10ms);
    }
    // The status line's: the same devices in the same order, and nothing else (no scene).
    const v1::Status line = rt->deviceStatus();
    rt->stop();
    ASSERT_EQ(line.devices_size(), 4);
    EXPECT_TRUE(reply.status().has_loop());
    EXPECT_FALSE(line.has_scene());
    EXPECT_FALSE(line.has_loop());
    for (int i = 0; i < 4; ++i) {
        EXPECT_EQ(line.devices(i).spec(), reply.status().devices(i).spec());
        EXPECT_EQ(line.devices(i).hand(), reply.status().devices(i).hand());
        EXPECT_GT(line.devices(i).samples(), 0u);
    }

    std::lock_guard lock(m);
    ASSERT_EQ(last.hand_count, 2);
    ASSERT_EQ(last_in.hand_count, 2);
    ASSERT_GT(last_in.hands[1].glove.seq, 0u);
    const model::Calibration defaults =
        model::Calibration::defaults(model::GloveLayout::CyberGlove22);
    const model::JointAngles want0 =
        model::clampToLimits(setup.config.model.hands[0], model::calibrate(defaults, setup.raw0));
    const model::JointAngles want1 = model::clampToLimits(
        setup.config.model.hands[1], model::calibrate(*setup.config.calibrations[1], setup.raw1));
    ASSERT_NE(want0, want1);
    EXPECT_EQ(last.hands[0].measured_angles, want0);
    EXPECT_EQ(last.hands[1].measured_angles, want1);
    // world_from_wrist = world_from_transmitter * sample * tracker_from_wrist, each hand its own.
    const model::Pose wrist0 = setup.tracker0 * setup.config.model.hands[0].tracker_from_wrist;
    const model::Pose world1 = setup.config.tracker_placements[1].world_from_transmitter;
    const model::Pose wrist1 =
        world1 * setup.tracker1 * setup.config.model.hands[1].tracker_from_wrist;
    EXPECT_TRUE(near(last.hands[0].measured_pose.world_from_wrist.position, wrist0.position));
    EXPECT_TRUE(near(last.hands[1].measured_pose.world_from_wrist.position, wrist1.position))
        << last.hands[1].measured_pose.world_from_wrist.position.z;

    // Each hand's glove then tracker, hand 0 first, every one streaming.
    ASSERT_TRUE(reply.ok()) << reply.message();
    ASSERT_EQ(reply.status().devices_size(), 4);
    const char* specs[] = {"glove-a", "tracker-a", "glove-b", "tracker-b"};
    for (int i = 0; i < 4; ++i) {
        const v1::DeviceStatus& d = reply.status().devices(i);
        EXPECT_EQ(d.spec(), specs[i]);
        EXPECT_EQ(d.role(), i % 2 == 0 ? v1::DEVICE_ROLE_GLOVE : v1::DEVICE_ROLE_TRACKER);
        EXPECT_GT(d.samples(), 0u) << d.DebugString();
    }
}

// A calibration pose, a new hand geometry: each names its hand and changes it alone.
TEST(RuntimeHands, AReplacedHandIsThatHandsAlone) {
    TwoHands setup;
    auto rt = setup.make();
    rt->start();
    ASSERT_EQ(rt->handCount(), 2);
    const model::HandGeometry right = rt->hand(0);
    model::HandGeometry other = model::onSide(rt->hand(1), model::Side::Right);
    EXPECT_EQ(rt->hand(1).side, model::Side::Left);
    const v1::ControlReply replaced = rt->replaceHand(1, other);
    EXPECT_TRUE(replaced.ok()) << replaced.message();
    EXPECT_EQ(rt->hand(1).side, model::Side::Right);
    EXPECT_EQ(rt->hand(0).side, right.side);
    EXPECT_FALSE(rt->replaceHand(2, other).ok());
    rt->stop();
}

namespace {

// What a tick gave each hand and the objects, to compare runs by.
struct Tick {
    std::uint64_t tick = 0;
    std::array<model::JointAngles, 2> measured{}, corrected{};
    std::array<model::Vec3, 2> wrist{};
    std::array<model::Vec3, 2> first_sensor{};
    std::vector<model::Vec3> objects;

    bool operator==(const Tick& o) const {
        return tick == o.tick && measured == o.measured && corrected == o.corrected &&
               wrist == o.wrist && first_sensor == o.first_sensor && objects == o.objects;
    }
};

runtime::TickObserver collect(std::mutex& m, std::vector<Tick>& out) {
    return [&m, &out](const model::TickResult& r, const runtime::TickInputs&) {
        Tick t;
        t.tick = r.tick;
        for (std::size_t h = 0; h < 2; ++h) {
            t.measured[h] = r.hands[h].measured_angles;
            t.corrected[h] = r.hands[h].corrected_angles;
            t.wrist[h] = r.hands[h].measured_pose.world_from_wrist.position;
            t.first_sensor[h] = r.hands[h].sensors[0].corrected_centre;
        }
        for (const auto& o : r.objects)
            t.objects.push_back(o.world_from_object.position);
        std::lock_guard lock(m);
        out.push_back(std::move(t));
    };
}

} // namespace

// A two-hand run recorded and replayed: every tick of both hands and of the objects the same,
// bit for bit, and the recording says it is of two hands (version 2) with both hands' devices.
TEST(RuntimeHands, ATwoHandRecordingReplaysBothHandsBitForBit) {
    const std::string rec = (std::filesystem::temp_directory_path() /
                             ("handd-hands-" + std::to_string(getpid()) + ".rec"))
                                .string();
    TwoHands setup;
    setup.config.scene = sim::makeScenario("roll-sphere")->scene();
    setup.config.record_input = rec;
    std::mutex m;
    std::vector<Tick> live, replayed;
    {
        auto rt = setup.make();
        rt->setTickObserver(collect(m, live));
        rt->start();
        for (int i = 0; i < 300; ++i) {
            std::this_thread::sleep_for(10ms);
            std::lock_guard lock(m);
            if (live.size() >= 150)
                break;
        }
        rt->stop();
    }
    const recording::InputRecording recording = recording::loadInputRecording(rec);
    ASSERT_EQ(recording.header.handCount(), 2);
    EXPECT_EQ(recording.header.glove_spec, "glove-a");
    EXPECT_EQ(recording.header.more_hands[0].glove_spec, "glove-b");
    EXPECT_EQ(recording.header.more_hands[0].tracker_spec, "tracker-b");
    EXPECT_FALSE(recording.gloves_1.empty());
    EXPECT_FALSE(recording.trackers_1.empty());

    runtime::RuntimeConfig config;
    config.realtime_priority = 0;
    runtime::Runtime replay(config, recording);
    ASSERT_EQ(replay.handCount(), 2);
    EXPECT_EQ(replay.hand(1).side, model::Side::Left) << "hand 1's geometry from its record";
    replay.setTickObserver(collect(m, replayed));
    replay.start();
    for (int i = 0; i < 500 && !replay.finished(); ++i)
        std::this_thread::sleep_for(10ms);
    replay.stop();
    std::lock_guard lock(m);
    ASSERT_GE(live.size(), 150u);
    ASSERT_EQ(replayed.size(), live.size());
    std::size_t differ = 0;
    for (std::size_t i = 0; i < live.size(); ++i)
        differ += !(live[i] == replayed[i]);
    EXPECT_EQ(differ, 0u);
    // Hand 1 was there: its wrist is where its own tracker put it, not hand 0's.
    EXPECT_NE(live.back().wrist[1], live.back().wrist[0]);
    std::filesystem::remove(rec);
}
