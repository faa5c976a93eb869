// Whole-step properties: the still hand, no gluing, determinism, corrected locations.
// links: handd_sim
#include <gtest/gtest.h>

#include <cstring>

#include "model/motion.hpp"
#include "tests/unit/harness/scenario_runner.hpp"

namespace handd::model {
namespace {

using handd::testing::ScenarioRunner;

int countState(const TickResult& r, SensorState s) {
    int n = 0;
    for (int i = 0; i < r.hands[0].sensor_count; ++i) {
        n += r.hands[0].sensors[static_cast<std::size_t>(i)].state == s ? 1 : 0;
    }
    return n;
}

TEST(ModelStep, StillHandDeepInsideMovesNothingForTenThousandTicks) {
    for (Mode mode : {Mode::Contact, Mode::Coupled, Mode::Grasp}) {
        ScenarioRunner run("still-hand", mode);
        run.tick(); // B: first penetration
        const Pose start = run.state.objects[0].world_from_object;
        int touching_ticks = 0;
        for (int i = 0; i < 10000; ++i) {
            run.tick();
            touching_ticks +=
                countState(run.result, SensorState::Free) < run.result.hands[0].sensor_count;
            const Pose& now = run.state.objects[0].world_from_object;
            ASSERT_EQ(std::memcmp(&now, &start, sizeof(Pose)), 0) << "tick " << i;
        }
        EXPECT_EQ(touching_ticks, 10000);
        // Deep inside: both tips penetrate by the 4 mm squeeze.
        const SensorResult& tip = run.result.hands[0].sensors[fingerSensorIndex(kIndex, 2)];
        EXPECT_EQ(tip.state, SensorState::Contact);
        EXPECT_GT(tip.profile.fc, 0.003);
        EXPECT_EQ(run.result.objects[0].linear_increment, Vec3(0.0));
        EXPECT_EQ(run.result.objects[0].angular_increment, Vec3(0.0));
    }
}

TEST(ModelStep, PressedBoxIsPushedAlongTheNormalAndNeverPulledBack) {
    ScenarioRunner run("press-release", Mode::Contact);
    const Vec3 start = run.state.objects[0].world_from_object.position;
    // The box's face towards the finger has the outward normal local +z: pushing is -z.
    const Vec3 push = run.state.objects[0].world_from_object.rotate(Vec3(0, 0, -1));
    double pushed = 0.0;
    double max_pushed = 0.0;
    bool touched = false;
    while (run.time() < run.scenario->duration()) {
        run.tick();
        const Vec3 now = run.state.objects[0].world_from_object.position;
        const double along = glm::dot(now - start, push);
        // Withdrawing transmits no normal part; what friction drags sideways while the
        // contact still holds is far below a micrometre a tick along the normal.
        ASSERT_GE(along, pushed - 1e-6) << "pulled back at t=" << run.time();
        pushed = along;
        max_pushed = std::max(max_pushed, along);
        const SensorResult& tip = run.result.hands[0].sensors[fingerSensorIndex(kIndex, 2)];
        touched = touched || tip.state != SensorState::Free;
    }
    EXPECT_TRUE(touched);
    EXPECT_GT(max_pushed, 0.005); // pressed well past first contact
    // After withdrawal the box rests where the finger left it, and the finger is free.
    EXPECT_EQ(run.result.hands[0].sensors[fingerSensorIndex(kIndex, 2)].state, SensorState::Free);
    EXPECT_GT(pushed, 0.99 * max_pushed);
}

// Bit for bit, field by field: the structs' padding bytes carry nothing.
template <typename T> bool sameBits(const T& a, const T& b) {
    return std::memcmp(&a, &b, sizeof(T)) == 0;
}

bool sameProfile(const ContactProfile& a, const ContactProfile& b) {
    return sameBits(a.fc, b.fc) && sameBits(a.fn, b.fn) && sameBits(a.ft, b.ft) &&
           sameBits(a.ft_norm, b.ft_norm) && sameBits(a.ft_reference_norm, b.ft_reference_norm) &&
           sameBits(a.fc_reference, b.fc_reference) && sameBits(a.mu, b.mu);
}

bool sameSensor(const SensorResult& a, const SensorResult& b) {
    bool same = a.state == b.state && a.transition == b.transition && a.object == b.object &&
                a.object_id == b.object_id && sameBits(a.measured_centre, b.measured_centre) &&
                sameBits(a.corrected_centre, b.corrected_centre) &&
                sameBits(a.displayed_centre, b.displayed_centre) && sameBits(a.normal, b.normal) &&
                sameProfile(a.profile, b.profile) && sameBits(a.displacement, b.displacement) &&
                sameBits(a.residual_penetration, b.residual_penetration) &&
                a.limit_reached == b.limit_reached && a.also_count == b.also_count;
    for (int j = 0; same && j < a.also_count; ++j) {
        const ContactResult& x = a.also[static_cast<std::size_t>(j)];
        const ContactResult& y = b.also[static_cast<std::size_t>(j)];
        same = x.state == y.state && x.transition == y.transition && x.object == y.object &&
               x.object_id == y.object_id && sameBits(x.corrected_centre, y.corrected_centre) &&
               sameBits(x.normal, y.normal) && sameProfile(x.profile, y.profile) &&
               sameBits(x.displacement, y.displacement);
    }
    return same;
}

TEST(ModelStep, TwoRunsOfTheSameInputAreBitwiseEqual) {
    ScenarioRunner a("demo");
    ScenarioRunner b("demo");
    for (int i = 0; i < 6000; ++i) {
        a.tick();
        b.tick();
        for (int s = 0; s < kMaxSensors; ++s) {
            ASSERT_TRUE(sameSensor(a.result.hands[0].sensors[static_cast<std::size_t>(s)],
                                   b.result.hands[0].sensors[static_cast<std::size_t>(s)]))
                << "tick " << i << " sensor " << s;
        }
        ASSERT_EQ(std::memcmp(&a.result.hands[0].corrected_pose, &b.result.hands[0].corrected_pose,
                              sizeof(HandPose)),
                  0);
        ASSERT_EQ(std::memcmp(a.result.objects.data(), b.result.objects.data(),
                              sizeof(ObjectResult) * a.result.objects.size()),
                  0);
    }
}

TEST(ModelStep, FreeSensorsReportTheirMeasuredCentreAndNoProfile) {
    ScenarioRunner run("press-release");
    run.tick();
    for (int i = 0; i < run.result.hands[0].sensor_count; ++i) {
        const SensorResult& s = run.result.hands[0].sensors[static_cast<std::size_t>(i)];
        ASSERT_EQ(s.state, SensorState::Free);
        EXPECT_EQ(s.transition, Transition::A);
        EXPECT_EQ(s.corrected_centre, s.measured_centre);
        EXPECT_EQ(s.object_id, -1);
        EXPECT_EQ(s.residual_penetration, 0.0);
    }
    // Nothing touches: the corrected posture is the measured one, bit for bit.
    EXPECT_EQ(run.result.hands[0].corrected_angles, run.result.hands[0].measured_angles);
}

TEST(ModelStep, CorrectedCentresStayOutsideTheObject) {
    ScenarioRunner run("roll-sphere");
    int checked = 0;
    while (run.time() < 3.0) {
        run.tick();
        for (int i = 0; i < run.result.hands[0].sensor_count; ++i) {
            const SensorResult& s = run.result.hands[0].sensors[static_cast<std::size_t>(i)];
            if (s.state == SensorState::Free) {
                continue;
            }
            const Object& o = run.state.objects[static_cast<std::size_t>(s.object)];
            // Correction places the centre at or beyond clearance r; contact keeps it there.
            ASSERT_GE(signedDistance(o, s.corrected_centre), 0.008 - 1e-6) << run.time();
            ASSERT_NEAR(glm::length(s.normal), 1.0, 1e-9);
            ++checked;
        }
    }
    EXPECT_GT(checked, 1000);
}

TEST(ModelStep, ResetContactsFreesEverySensor) {
    ScenarioRunner run("still-hand");
    run.runUntil(0.5);
    ASSERT_LT(countState(run.result, SensorState::Free), run.result.hands[0].sensor_count);
    resetContacts(run.state);
    for (const SensorContacts& contacts : run.state.hands[0].sensors) {
        for (const SensorMemory& m : contacts) {
            EXPECT_EQ(m.state, SensorState::Free);
        }
    }
    run.tick();
    EXPECT_EQ(run.result.hands[0].sensors[fingerSensorIndex(kIndex, 2)].transition, Transition::B);
}

} // namespace
} // namespace handd::model
