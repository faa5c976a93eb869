// The paper's experiments as scenario tests: Fig. 12 (orienting a cylinder), Fig. 13 (rolling),
// a pinch carried sideways, each through the daemon's path (sim devices at 100/120 Hz, raw
// channels through the calibration, samples held between 1 kHz ticks).
// links: handd_sim
#include <gtest/gtest.h>

#include "model/motion.hpp"
#include "tests/unit/harness/model_harness.hpp"
#include "tests/unit/harness/scenario_runner.hpp"

namespace handd::model {
namespace {

using handd::testing::DeviceRunner;

constexpr int kIndexTip = fingerSensorIndex(kIndex, 2);
constexpr int kThumbTip = fingerSensorIndex(kThumb, 2);

// Rotation of the object between two poses as an Euler vector, world frame.
Vec3 turned(const Pose& from, const Pose& to) {
    return vectorFromRotation(to.orientation * glm::conjugate(from.orientation));
}

// The pinch scripts squeeze from 0.8 s to 2.6 s and roll (or slide) from 1.2 s to 2.4 s.
constexpr double kRollStart = 1.2;
constexpr double kRollEnd = 2.5;

// What the tips did and what the object did over the first roll, from the measured centres.
// Rolling without slip between two tips, the surface under each moves with the tip's motion
// along that surface: each tick turns the object by a x (t_index - t_thumb) / 2R, with a the
// unit thumb-to-index axis and t the tips' motions in their tangent planes (the planes of the
// normals the frames carry). `rolled` is that sum times R.
struct Roll {
    Vec3 rotation{0.0};
    Vec3 translation{0.0};
    Vec3 rolled{0.0};          // sum of a x (t_index - t_thumb) / 2
    Vec3 mean_tip_motion{0.0}; // the tips' average motion
    int both_held = 0;         // ticks with both tips in CONTACT
    int ticks = 0;

    double noSlipAngle(double radius) const { return glm::length(rolled) / radius; }
    Vec3 noSlipAxis() const { return glm::normalize(rolled); }
};

// The part of a tip's motion d along the surface whose normal is n.
Vec3 alongSurface(const Vec3& d, const Vec3& n) {
    return d - glm::dot(d, n) * n;
}

Roll firstRoll(DeviceRunner& run) {
    run.runUntil(kRollStart);
    const Pose before = run.state.objects[0].world_from_object;
    const Vec3 index0 = run.result.hands[0].sensors[kIndexTip].measured_centre;
    const Vec3 thumb0 = run.result.hands[0].sensors[kThumbTip].measured_centre;
    Roll out;
    while (run.time() < kRollEnd) {
        const SensorResult index = run.result.hands[0].sensors[kIndexTip];
        const SensorResult thumb = run.result.hands[0].sensors[kThumbTip];
        run.tick();
        ++out.ticks;
        const SensorResult& i = run.result.hands[0].sensors[kIndexTip];
        const SensorResult& t = run.result.hands[0].sensors[kThumbTip];
        out.both_held += i.state == SensorState::Contact && t.state == SensorState::Contact;
        const Vec3 a = glm::normalize(index.measured_centre - thumb.measured_centre);
        const Vec3 rel = alongSurface(i.measured_centre - index.measured_centre, index.normal) -
                         alongSurface(t.measured_centre - thumb.measured_centre, thumb.normal);
        out.rolled += 0.5 * glm::cross(a, rel);
    }
    const Pose after = run.state.objects[0].world_from_object;
    out.rotation = turned(before, after);
    out.translation = after.position - before.position;
    out.mean_tip_motion = 0.5 * (run.result.hands[0].sensors[kIndexTip].measured_centre - index0 +
                                 run.result.hands[0].sensors[kThumbTip].measured_centre - thumb0);
    return out;
}

DeviceRunner daemonLike(std::string_view scenario, Mode mode = Mode::Contact) {
    return DeviceRunner(scenario, mode, DeviceRunner::Rates{});
}

TEST(PaperFig13, TheSphereRollsAtTheNoSlipRateAboutTheAxisTheTipsGive) {
    DeviceRunner run = daemonLike("roll-sphere");
    const Roll roll = firstRoll(run);
    const double angle = glm::length(roll.rotation);
    const double nominal = roll.noSlipAngle(0.025); // about 0.38 rad for 10 mm each way
    ASSERT_GT(nominal, 0.3);
    EXPECT_NEAR(angle, nominal, 0.05 * nominal) << "the mean torsor rolls without slip";
    EXPECT_GT(glm::dot(roll.rotation / angle, roll.noSlipAxis()), 0.99);
    EXPECT_LT(glm::length(roll.translation), 0.0015);
    // mu stays below mu_max through the roll, so the contacts stay in CONTACT.
    EXPECT_GE(roll.both_held, roll.ticks * 98 / 100);
}

TEST(PaperFig13, ThePapersPlainSumRollsTwiceAsFast) {
    DeviceRunner run = daemonLike("roll-sphere");
    run.model.params.torsor = Torsor::Sum;
    const Roll roll = firstRoll(run);
    const double nominal = roll.noSlipAngle(0.025);
    EXPECT_NEAR(glm::length(roll.rotation), 2.0 * nominal, 0.2 * nominal);
}

TEST(PaperFig12, TheCylinderTurnsAboutItsOwnAxisAtTheNoSlipRate) {
    for (Mode mode : {Mode::Contact, Mode::Coupled}) {
        SCOPED_TRACE(mode == Mode::Contact ? "contact" : "coupled");
        DeviceRunner run = daemonLike("orient-cylinder", mode);
        const Vec3 cylinder_axis = run.state.objects[0].world_from_object.rotate(Vec3(0, 0, 1));
        const Roll roll = firstRoll(run);
        const double angle = glm::length(roll.rotation);
        const double nominal = roll.noSlipAngle(0.012); // about 0.75 rad
        ASSERT_GT(nominal, 0.6);
        EXPECT_NEAR(angle, nominal, 0.05 * nominal);
        // About its own axis, which is the axis the tips' motion gives, in their sense.
        EXPECT_GT(std::abs(glm::dot(roll.rotation / angle, cylinder_axis)), 0.99);
        EXPECT_GT(glm::dot(roll.rotation / angle, roll.noSlipAxis()), 0.99);
        // The two contacts cancel: the net translation stays small against 10 mm of travel.
        EXPECT_LT(glm::length(roll.translation), 0.0015);
        EXPECT_GE(roll.both_held, roll.ticks * 95 / 100);
    }
}

TEST(PinchTranslate, APinchMovedSidewaysCarriesTheObjectOneToOne) {
    DeviceRunner run = daemonLike("pinch-translate");
    const Roll slide = firstRoll(run);
    const double fingers = glm::length(slide.mean_tip_motion);
    ASSERT_GT(fingers, 0.009);
    EXPECT_NEAR(glm::length(slide.translation), fingers, 0.05 * fingers);
    EXPECT_GT(glm::dot(glm::normalize(slide.translation), slide.mean_tip_motion / fingers), 0.99);
    EXPECT_LT(glm::length(slide.rotation), 0.05);
    EXPECT_GE(slide.both_held, slide.ticks * 98 / 100);
}

TEST(PinchTranslate, ThePapersPlainSumCarriesItTwiceAsFar) {
    DeviceRunner run = daemonLike("pinch-translate");
    run.model.params.torsor = Torsor::Sum;
    const Roll slide = firstRoll(run);
    const double fingers = glm::length(slide.mean_tip_motion);
    EXPECT_NEAR(glm::length(slide.translation), 2.0 * fingers, 0.2 * fingers);
}

TEST(PaperFig13, PaperWeightingTurnsTheSameWayWithAGainInMetres) {
    DeviceRunner inverse = daemonLike("roll-sphere");
    DeviceRunner paper = daemonLike("roll-sphere");
    paper.model.params.weighting = MomentWeighting::Paper;
    const Roll a = firstRoll(inverse);
    const Roll b = firstRoll(paper);
    ASSERT_GT(glm::length(b.rotation), 0.0);
    EXPECT_GT(glm::dot(glm::normalize(a.rotation), glm::normalize(b.rotation)), 0.99);
    // With w = 1 the moment carries the lever arm squared (R² = 6.25e-4 m²): a turn that
    // much smaller, up to the little the two runs' contacts differ.
    EXPECT_NEAR(glm::length(b.rotation) / glm::length(a.rotation), 0.025 * 0.025, 2e-4);
}

TEST(PaperScenarios, RotationGainScalesTheTurn) {
    DeviceRunner one = daemonLike("roll-sphere");
    DeviceRunner half = daemonLike("roll-sphere");
    half.model.params.kr = 0.5;
    const double a = glm::length(firstRoll(one).rotation);
    const double b = glm::length(firstRoll(half).rotation);
    EXPECT_NEAR(b / a, 0.5, 0.05);
}

// The exact joint angles fed every tick (no device, no calibration) give the same roll as the
// daemon's path, within what holding 100 Hz samples changes.
TEST(PaperFig13, ExactAnglesAndTheDaemonsPathAgree) {
    handd::testing::ScenarioRunner exact("roll-sphere", Mode::Contact);
    DeviceRunner held = daemonLike("roll-sphere");
    exact.runUntil(kRollEnd);
    held.runUntil(kRollEnd);
    const Pose a = exact.state.objects[0].world_from_object;
    const Pose b = held.state.objects[0].world_from_object;
    EXPECT_LT(glm::length(a.position - b.position), 2e-4);
    EXPECT_LT(glm::length(turned(a, b)), 0.01);
}

} // namespace
} // namespace handd::model
