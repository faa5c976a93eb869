// Simulated devices: they sample their scenario on their own threads with the layout's channels.
// links: handd_sim handd_os
#include <atomic>
#include <chrono>
#include <cmath>
#include <mutex>
#include <thread>

#include <gtest/gtest.h>

#include "daemon/sim/scenario.hpp"
#include "daemon/sim/sim_devices.hpp"

using namespace handd;
using namespace std::chrono_literals;

TEST(Sim, UnknownScenarioThrows) {
    EXPECT_THROW(sim::makeGlove("no-such-scenario"), std::invalid_argument);
    EXPECT_THROW(sim::makeTracker("no-such-scenario"), std::invalid_argument);
}

TEST(Sim, EveryNamedScenarioMakesBothDevices) {
    for (auto name : sim::scenarioNames()) {
        EXPECT_NO_THROW(sim::makeGlove(name)) << name;
        EXPECT_NO_THROW(sim::makeTracker(name)) << name;
    }
}

TEST(Sim, GloveProducesConsecutiveSamplesOfItsLayout) {
    auto glove = sim::makeGlove("demo", model::GloveLayout::FiveDT14);
    EXPECT_EQ(glove->spec(), "sim:demo");
    EXPECT_EQ(glove->layout(), model::layoutName(model::GloveLayout::FiveDT14));
    EXPECT_EQ(glove->channelCount(), model::channelCount(model::GloveLayout::FiveDT14));
    std::mutex m;
    std::vector<drivers::GloveSample> samples;
    glove->start([&](const drivers::GloveSample& s) {
        std::lock_guard lock(m);
        samples.push_back(s);
    });
    // Wait for a few samples, with a generous bound: this checks content, not timing.
    for (int i = 0; i < 200; ++i) {
        std::this_thread::sleep_for(10ms);
        std::lock_guard lock(m);
        if (samples.size() >= 5)
            break;
    }
    glove->stop();
    std::lock_guard lock(m);
    ASSERT_GE(samples.size(), 5u);
    for (std::size_t i = 0; i < samples.size(); ++i) {
        EXPECT_EQ(samples[i].seq, i + 1);
        EXPECT_EQ(samples[i].channel_count, glove->channelCount());
        if (i > 0) {
            EXPECT_GT(samples[i].device_time_ns, samples[i - 1].device_time_ns);
        }
        // Raw values are what rawFromAngles gives: calibrating them lands within joint
        // ranges of a few radians, not garbage.
        const auto angles = model::calibrate(
            model::Calibration::defaults(model::GloveLayout::FiveDT14),
            std::span<const double>(samples[i].channels.data(),
                                    static_cast<std::size_t>(samples[i].channel_count)));
        for (double a : angles)
            EXPECT_LT(std::abs(a), 4.0);
    }
    // Stopped means stopped: no sample after stop() returns.
    const auto n = samples.size();
    std::this_thread::sleep_for(50ms);
    EXPECT_EQ(samples.size(), n);
}

TEST(Sim, TrackerGivesUnitQuaternionsOfTheScenario) {
    auto tracker = sim::makeTracker("still-hand");
    std::atomic<int> count{0};
    std::atomic<bool> bad{false};
    tracker->start([&](const drivers::TrackerSample& s) {
        const auto& q = s.orientation;
        bad = bad || std::abs(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3] - 1.0) > 1e-9;
        ++count;
    });
    for (int i = 0; i < 200 && count < 5; ++i)
        std::this_thread::sleep_for(10ms);
    tracker->stop();
    EXPECT_GE(count.load(), 5);
    EXPECT_FALSE(bad.load());
}

// A two-hand scenario's devices, one glove and one tracker per hand from the one spec: hand
// h's play the scenario's hand h (the left's glove reports a left hand), and a hand the
// scenario does not have is refused.
TEST(Sim, EachHandOfATwoHandScenarioHasItsOwnDevices) {
    const auto scenario = sim::makeScenario("hand-over");
    ASSERT_EQ(scenario->handCount(), 2);
    for (int hand = 0; hand < 2; ++hand) {
        sim::SimOptions options;
        options.scenario = "hand-over";
        options.hand = hand;
        auto glove = sim::makeGlove(options);
        auto tracker = sim::makeTracker(options);
        EXPECT_EQ(glove->handedness(),
                  hand == 0 ? drivers::Handedness::Right : drivers::Handedness::Left);
        EXPECT_EQ(glove->spec(), "sim:hand-over");
        std::mutex m;
        std::vector<drivers::GloveSample> gloves;
        std::vector<drivers::TrackerSample> trackers;
        glove->start([&](const drivers::GloveSample& s) {
            std::lock_guard lock(m);
            gloves.push_back(s);
        });
        tracker->start([&](const drivers::TrackerSample& s) {
            std::lock_guard lock(m);
            trackers.push_back(s);
        });
        for (int i = 0; i < 200; ++i) {
            std::this_thread::sleep_for(10ms);
            std::lock_guard lock(m);
            if (gloves.size() >= 3 && trackers.size() >= 3)
                break;
        }
        glove->stop();
        tracker->stop();
        std::lock_guard lock(m);
        ASSERT_GE(gloves.size(), 3u);
        ASSERT_GE(trackers.size(), 3u);
        const auto at = [](std::int64_t t_ns) {
            return static_cast<double>(t_ns - sim::scenarioOriginNs()) * 1e-9;
        };
        const auto calibration = model::Calibration::defaults(model::GloveLayout::CyberGlove22);
        for (const auto& s : gloves) {
            const auto angles = model::calibrate(
                calibration, std::span<const double>(s.channels.data(),
                                                     static_cast<std::size_t>(s.channel_count)));
            const auto expected = scenario->angles(at(s.device_time_ns), hand);
            for (std::size_t j = 0; j < angles.size(); ++j)
                EXPECT_NEAR(angles[j], expected[j], 1e-6) << "hand " << hand << " joint " << j;
        }
        for (const auto& s : trackers) {
            const model::Pose expected = scenario->worldFromTracker(at(s.device_time_ns), hand);
            EXPECT_NEAR(s.position[0], expected.position.x, 1e-12) << "hand " << hand;
            EXPECT_NEAR(s.position[1], expected.position.y, 1e-12) << "hand " << hand;
            EXPECT_NEAR(s.position[2], expected.position.z, 1e-12) << "hand " << hand;
        }
    }
    // Hand 0's and hand 1's trackers are apart (the hands start on either side).
    EXPECT_GT(glm::length(scenario->worldFromTracker(0.0, 0).position -
                          scenario->worldFromTracker(0.0, 1).position),
              0.1);
    sim::SimOptions two;
    two.scenario = "hand-over";
    two.hand = 2;
    EXPECT_THROW(sim::makeGlove(two), std::invalid_argument);
    EXPECT_THROW(sim::makeTracker(two), std::invalid_argument);
    sim::SimOptions one;
    one.scenario = "roll-sphere";
    one.hand = 1;
    EXPECT_THROW(sim::makeGlove(one), std::invalid_argument);
}

// `side=left` still mirrors a one-hand scenario (its glove reports a left hand); a two-hand
// scenario mirrored keeps hand 0 the right and hand 1 the left, their roles swapped.
TEST(Sim, TheLeftSideMirrorsOneHandAndSwapsTheRolesOfTwo) {
    sim::SimOptions one;
    one.scenario = "roll-sphere";
    one.side = model::Side::Left;
    EXPECT_EQ(sim::makeGlove(one)->handedness(), drivers::Handedness::Left);
    const auto right = sim::makeScenario("hand-over");
    const auto left = sim::makeScenario("hand-over", model::Side::Left);
    ASSERT_EQ(left->handCount(), 2);
    EXPECT_EQ(left->side(0), model::Side::Right);
    EXPECT_EQ(left->side(1), model::Side::Left);
    EXPECT_EQ(left->handGeometry(1).side, model::Side::Left);
    for (const double t : {0.0, 2.5, 4.0, 6.0}) {
        for (int h = 0; h < 2; ++h) {
            const model::Pose a = left->worldFromTracker(t, h);
            const model::Pose b = model::mirrored(right->worldFromTracker(t, 1 - h));
            EXPECT_LT(glm::length(a.position - b.position), 1e-15);
            EXPECT_EQ(left->angles(t, h), right->angles(t, 1 - h));
        }
    }
    sim::SimOptions mirrored;
    mirrored.scenario = "hand-over";
    mirrored.side = model::Side::Left;
    mirrored.hand = 1;
    EXPECT_EQ(sim::makeGlove(mirrored)->handedness(), drivers::Handedness::Left);
    // box-carry's palms: both hands have their palm sensors.
    const auto box = sim::makeScenario("box-carry");
    EXPECT_EQ(box->handGeometry(0).sensor_count, model::kMaxSensors);
    EXPECT_EQ(box->handGeometry(1).sensor_count, model::kMaxSensors);
    EXPECT_EQ(sim::makeScenario("roll-sphere")->handCount(), 1);
}
