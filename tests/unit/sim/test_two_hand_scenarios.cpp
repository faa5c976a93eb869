// The two-hand scenarios through the model: the figures for hand-over, box-carry and
// roll-held, exact and at device rates, in the roles as scripted and swapped.
// links: handd_sim
// shards: 4
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <ostream>
#include <string>

#include "model/motion.hpp"
#include "tests/unit/harness/model_harness.hpp"
#include "tests/unit/harness/scenario_runner.hpp"

namespace handd::model {
namespace {

using handd::testing::DeviceRunner;
using handd::testing::ScenarioRunner;

constexpr int kThumbTip = fingerSensorIndex(kThumb, 2);
constexpr int kIndexTip = fingerSensorIndex(kIndex, 2);
constexpr int kPalmCentre = kFingerSensors; // the first palm sensor, mid-palm

// How a run is driven: exact inputs each tick, or the devices' samples (glove 100 Hz, tracker
// 120 Hz, ticks 1 kHz; also 50/240 Hz and 500/60 Hz), hand 1's devices in phase with hand 0's
// or some ms behind; the roles as scripted (the right gives, or rolls) or swapped (the
// scenario mirrored).
struct Drive {
    bool devices = false;
    double lag = 0.0;
    bool swapped = false;
    double glove_hz = 100.0;
    double tracker_hz = 120.0;
};

// How gtest (and so ctest's test names) print a drive: its fields, not its bytes.
void PrintTo(const Drive& d, std::ostream* out) {
    *out << (d.devices ? "devices" : "exact") << " glove " << d.glove_hz << " Hz tracker "
         << d.tracker_hz << " Hz lag " << d.lag << (d.swapped ? " swapped" : " as scripted");
}

std::string driveName(const ::testing::TestParamInfo<Drive>& info) {
    const Drive& d = info.param;
    std::string s = d.devices ? "Devices" : "Exact";
    if (d.devices && (d.glove_hz != 100.0 || d.tracker_hz != 120.0)) {
        s += std::to_string(static_cast<int>(d.glove_hz)) + "x" +
             std::to_string(static_cast<int>(d.tracker_hz));
    }
    if (d.lag > 0.0) {
        s += "Lagged";
    }
    return s + (d.swapped ? "Swapped" : "AsScripted");
}

const auto kDrives = ::testing::Values(
    Drive{false, 0.0, false}, Drive{false, 0.0, true}, Drive{true, 0.0, false},
    Drive{true, 0.0043, false}, Drive{true, 0.0043, true}, Drive{true, 0.0031, false, 50.0, 240.0},
    Drive{true, 0.0071, true, 500.0, 60.0});

// One run of a scenario, either way, behind one interface.
struct TwoHandRun {
    TwoHandRun(std::string_view name, const Drive& d, Mode mode = Mode::Coupled, int hands = 2)
        : drive(d) {
        auto scenario = sim::makeScenario(name, d.swapped ? Side::Left : Side::Right);
        if (d.devices) {
            DeviceRunner::Rates rates;
            rates.glove_hz = d.glove_hz;
            rates.tracker_hz = d.tracker_hz;
            rates.second_hand_lag_s = d.lag;
            device = std::make_unique<DeviceRunner>(std::move(scenario), mode, rates);
        } else {
            exact = std::make_unique<ScenarioRunner>(name, mode);
            exact->scenario = std::move(scenario);
        }
        // A one-hand model of a two-hand scenario: only hand 0 plays (the tests that show
        // what the second hand does).
        model().hand_count = hands;
        for (int h = 0; h < hands; ++h) {
            model().hands[static_cast<std::size_t>(h)] = scenario_().handGeometry(h);
        }
        state() = makeState(model(), scenario_().scene());
        result() = makeResult(state());
    }
    void tick() { device ? device->tick() : exact->tick(); }
    double time() const { return device ? device->time() : exact->time(); }
    Model& model() { return device ? device->model : exact->model; }
    State& state() { return device ? device->state : exact->state; }
    TickResult& result() { return device ? device->result : exact->result; }
    const sim::Scenario& scenario_() const { return device ? *device->scenario : *exact->scenario; }
    // The hand that plays the scripted hand h (hand 0 the right, as scripted).
    int role(int h) const { return drive.swapped ? 1 - h : h; }
    const SensorResult& sensor(int hand, int s) {
        return result().hands[static_cast<std::size_t>(hand)].sensors[static_cast<std::size_t>(s)];
    }

    Drive drive;
    std::unique_ptr<DeviceRunner> device;
    std::unique_ptr<ScenarioRunner> exact;
};

// A figure in the test's XML report (--gtest_output=xml:FILE), for the docs' table.
void record(const std::string& key, double value) {
    char text[32];
    std::snprintf(text, sizeof text, "%.6g", value);
    ::testing::Test::RecordProperty(key, text);
}

// How far a point of a sphere of `radius` (or a box of that half-diagonal) moved between two
// poses of it: the centre's displacement plus the turn at its surface.
double reach(const Pose& a, const Pose& b, double radius) {
    const double turn =
        glm::length(vectorFromRotation(b.orientation * glm::conjugate(a.orientation)));
    return glm::length(b.position - a.position) + turn * radius;
}

Pose wristFrom(const TwoHandRun& run, State& state, int hand, const Pose& world_from_object) {
    (void)run;
    return state.hands[static_cast<std::size_t>(hand)].world_from_wrist.inverse() *
           world_from_object;
}

// ---- hand-over -------------------------------------------------------------------------

class HandOver : public ::testing::TestWithParam<Drive> {};

// The giver holds the sphere securely, the taker takes it: on every tick from the giver's
// first secure grasp to the taker's letting go (6.8 s) one hand holds it securely, the holder
// changes exactly once, from the giver to the taker, and the sphere's pose in the holder's
// wrist frame stays within 1 mm (any point of it) of where that holder's grasp began.
TEST_P(HandOver, OneHandAlwaysHoldsItRigidlyAndItPassesOnce) {
    TwoHandRun run("hand-over", GetParam());
    const int giver = run.role(0);
    const int taker = run.role(1);
    const double radius = run.scenario_().scene()[0].shape.radius;
    const Vec3 start = run.state().objects[0].world_from_object.position;
    int holder = -1;
    int passes = 0;
    Pose held{};
    double worst = 0.0;
    double first_secure = -1.0;
    while (run.time() < 6.8) {
        run.tick();
        const ObjectResult& o = run.result().objects[0];
        if (holder < 0) {
            if (o.grasp != GraspState::SecureGrasp) {
                ASSERT_LT(run.time(), 1.0) << "the giver holds it within a second";
                continue;
            }
            ASSERT_EQ(o.hand, giver);
            first_secure = run.time();
        }
        ASSERT_EQ(o.grasp, GraspState::SecureGrasp) << "dropped at t=" << run.time();
        if (o.hand != holder) {
            passes += holder >= 0;
            holder = o.hand;
            held = wristFrom(run, run.state(), holder, o.world_from_object);
        }
        worst = std::max(
            worst, reach(held, wristFrom(run, run.state(), holder, o.world_from_object), radius));
    }
    EXPECT_GT(first_secure, 0.0);
    EXPECT_EQ(passes, 1);
    EXPECT_EQ(holder, taker);
    record("worst_rigid_m", worst);
    record("first_secure_s", first_secure);
    EXPECT_LT(worst, 0.001) << "rigid in the holder's wrist frame within 1 mm";
    // It went from the giver's side to the taker's: across the x = 0 plane, 20 cm and more.
    const Vec3 end = run.state().objects[0].world_from_object.position;
    EXPECT_GT(glm::length(end - start), 0.2);
    EXPECT_LT(start.x * end.x, 0.0);
    // The taker lets it go at the end: from the tick no sensor touches it, it stays there.
    bool free = false;
    Pose rest{};
    while (run.time() < run.scenario_().duration() - 0.01) {
        run.tick();
        bool touched = false;
        for (int h = 0; h < 2; ++h) {
            for (int s = 0; s < kFingerSensors; ++s) {
                touched = touched || run.sensor(h, s).state != SensorState::Free;
            }
        }
        // Until the grasp ends (t_release later) the still wrist's carry may round its pose.
        const Pose& now = run.state().objects[0].world_from_object;
        if (free) {
            ASSERT_LT(reach(rest, now, radius), 1e-12) << "moved after it was let go";
        } else if (!touched) {
            free = true;
            rest = now;
        }
    }
    EXPECT_TRUE(free);
    EXPECT_NE(run.result().objects[0].grasp, GraspState::SecureGrasp);
}

INSTANTIATE_TEST_SUITE_P(Drives, HandOver, kDrives, driveName);

// The giver alone (a one-hand model): nobody takes the sphere, so its grasp ends when the giver
// opens, which the test above would have caught as a drop.
TEST(HandOverRules, WithoutTheTakerTheSphereIsLetGo) {
    TwoHandRun run("hand-over", Drive{true, 0.0, false}, Mode::Coupled, 1);
    bool secure = false;
    double lost = -1.0;
    while (run.time() < 6.8 && lost < 0.0) {
        run.tick();
        const bool now = run.result().objects[0].grasp == GraspState::SecureGrasp;
        lost = secure && !now ? run.time() : lost;
        secure = secure || now;
    }
    EXPECT_TRUE(secure);
    EXPECT_GT(lost, 4.3) << "held until the giver opens";
    EXPECT_LT(lost, 5.0);
}

// ---- box-carry -------------------------------------------------------------------------

struct BoxFigures {
    double lift = 0.0;         // the box's rise, m
    double off_midpoint = 0.0; // the largest distance of a box point from its place that
                               // follows the palms' midpoint, while they touch it
    bool secure = false;       // some tick had a secure grasp
    double released_at = -1.0; // the first tick with no palm touching after the lift
    bool moved_after = false;  // the box moved after that
    int palms = 0;             // most palm contacts at once
};

BoxFigures carryBox(TwoHandRun& run) {
    BoxFigures f;
    const Object& box = run.state().objects[0];
    const double half_diagonal = glm::length(box.shape.half_extents);
    const Pose start = box.world_from_object;
    bool touching = false;
    Vec3 mid0(0.0);
    Pose box0{};
    Pose rest{};
    while (run.time() < run.scenario_().duration() - 0.01) {
        run.tick();
        const Vec3 mid = 0.5 * (run.sensor(0, kPalmCentre).measured_centre +
                                run.sensor(1, kPalmCentre).measured_centre);
        int palms = 0;
        for (int h = 0; h < 2; ++h) {
            for (int s = kFingerSensors;
                 s < run.result().hands[static_cast<std::size_t>(h)].sensor_count; ++s) {
                palms += run.sensor(h, s).state != SensorState::Free;
            }
            for (int s = 0; s < kFingerSensors; ++s) {
                EXPECT_EQ(run.sensor(h, s).state, SensorState::Free) << "only palms touch it";
            }
        }
        f.palms = std::max(f.palms, palms);
        f.secure = f.secure || run.result().objects[0].grasp == GraspState::SecureGrasp;
        const Pose& now = run.state().objects[0].world_from_object;
        if (palms > 0 && !touching) {
            touching = true;
            mid0 = mid;
            box0 = now;
        }
        if (palms > 0) {
            const Pose follows{box0.position + (mid - mid0), box0.orientation};
            f.off_midpoint = std::max(f.off_midpoint, reach(follows, now, half_diagonal));
        }
        if (touching && palms == 0 && f.released_at < 0.0) {
            f.released_at = run.time();
            rest = now;
        }
        if (f.released_at >= 0.0) {
            f.moved_after = f.moved_after || !(now == rest);
        }
        f.lift = std::max(f.lift, now.position.z - start.position.z);
    }
    return f;
}

class BoxCarry : public ::testing::TestWithParam<Drive> {};

// Two palms squeeze the box and lift it: no secure grasp ever, the box rises 12 cm (at least
// 10) and follows the palms' midpoint within 2 mm at any of its points; once they let go it
// does not move again.
TEST_P(BoxCarry, TwoPalmsLiftItWithoutAGraspAndItRestsOnceReleased) {
    TwoHandRun run("box-carry", GetParam());
    const BoxFigures f = carryBox(run);
    record("lift_m", f.lift);
    record("off_midpoint_m", f.off_midpoint);
    record("released_s", f.released_at);
    EXPECT_FALSE(f.secure);
    EXPECT_EQ(f.palms, 10) << "all five palm sensors of both hands";
    EXPECT_GE(f.lift, 0.10);
    EXPECT_NEAR(f.lift, 0.12, 0.002);
    EXPECT_LT(f.off_midpoint, 0.002);
    EXPECT_GT(f.released_at, 6.0);
    EXPECT_LT(f.released_at, 6.8);
    EXPECT_FALSE(f.moved_after);
}

INSTANTIATE_TEST_SUITE_P(Drives, BoxCarry, kDrives, driveName);

// What the carry relies on. One palm alone pushes the box away and lifts it by its contacts'
// mean only while it touches; and with µmax lowered to 0.2 the lift's µ (about 0.28 at the
// shallowest palm sensor) slides instead of holding, so the palms leave the box behind.
TEST(BoxCarryRules, OnePalmOrASlipperyBoxIsNotCarried) {
    {
        TwoHandRun one("box-carry", Drive{true, 0.0, false}, Mode::Coupled, 1);
        const Pose start = one.state().objects[0].world_from_object;
        while (one.time() < 6.0) {
            one.tick();
        }
        const Vec3 moved = one.state().objects[0].world_from_object.position - start.position;
        EXPECT_LT(moved.x, -0.005) << "pushed away from the one palm";
    }
    {
        TwoHandRun slippery("box-carry", Drive{true, 0.0, false});
        std::vector<Object> scene = slippery.scenario_().scene();
        scene[0].mu_max = 0.2;
        slippery.state() = makeState(slippery.model(), scene);
        slippery.result() = makeResult(slippery.state());
        const BoxFigures f = carryBox(slippery);
        EXPECT_LT(f.lift, 0.10) << "the palms slid up the box";
        EXPECT_GT(f.off_midpoint, 0.01);
    }
}

// ---- roll-held -------------------------------------------------------------------------

// The sphere's turn over each of the two grips of the roll, scripted from `start`.
struct Turns {
    std::array<Vec3, 2> turn{};
    double translation = 0.0;
};

// Runs to the end, measuring the two rolls (roll-sphere's windows, delayed by `delay`).
template <typename Tick> Turns rolls(TwoHandRun& run, double delay, Tick&& each) {
    Turns t;
    const std::array<std::array<double, 2>, 2> windows{{{1.15, 2.55}, {5.15, 6.55}}};
    std::array<Quat, 2> at{};
    const Vec3 start = run.state().objects[0].world_from_object.position;
    while (run.time() < run.scenario_().duration() - 0.01) {
        run.tick();
        each();
        const Pose& now = run.state().objects[0].world_from_object;
        t.translation = std::max(t.translation, glm::length(now.position - start));
        for (std::size_t r = 0; r < 2; ++r) {
            if (std::abs(run.time() - (windows[r][0] + delay)) < 5e-4) {
                at[r] = now.orientation;
            }
            if (std::abs(run.time() - (windows[r][1] + delay)) < 5e-4) {
                t.turn[r] = vectorFromRotation(now.orientation * glm::conjugate(at[r]));
            }
        }
    }
    return t;
}

Turns oneHandRoll(const Drive& d, Torsor torsor) {
    TwoHandRun run("roll-sphere", Drive{d.devices, 0.0, d.swapped, d.glove_hz, d.tracker_hz},
                   Mode::Coupled, 1);
    run.model().params.torsor = torsor;
    return rolls(run, 0.0, [] {});
}

class RollHeld : public ::testing::TestWithParam<Drive> {};

// The holder's pinch holds the sphere securely throughout and its tips stay where they hold it
// (CONTACT, their contact points still within 1 mm); the roller's pinch, never secure, turns
// it about the same axis as in roll-sphere by half roll-sphere's angle: the mean torsor counts
// the holder's two still contacts among the four acting (docs/model.md).
TEST_P(RollHeld, TheHoldersPinchStaysStillWhileTheOtherRollsTheSphere) {
    const Drive d = GetParam();
    TwoHandRun run("roll-held", d);
    const int roller = run.role(0);
    const int holder = run.role(1);
    std::array<Vec3, 2> anchor{};
    double anchor_moved = 0.0;
    bool roller_secure = false;
    int both = 0;
    const double r = run.model().hands[0].sensors[kIndexTip].radius;
    const Turns held = rolls(run, 1.0, [&] {
        const ObjectResult& o = run.result().objects[0];
        roller_secure =
            roller_secure || run.state().hands[static_cast<std::size_t>(roller)].grasp[0].state ==
                                 GraspState::SecureGrasp;
        if (run.time() < 1.0 || run.time() > 9.5) {
            return;
        }
        ASSERT_EQ(o.grasp, GraspState::SecureGrasp) << "t=" << run.time();
        ASSERT_EQ(o.hand, holder) << "t=" << run.time();
        for (std::size_t k = 0; k < 2; ++k) {
            const SensorResult& tip = run.sensor(holder, k == 0 ? kThumbTip : kIndexTip);
            ASSERT_EQ(tip.state, SensorState::Contact) << "t=" << run.time();
            const Vec3 point = tip.corrected_centre - r * tip.normal;
            if (anchor[k] == Vec3(0.0)) {
                anchor[k] = point;
            }
            anchor_moved = std::max(anchor_moved, glm::length(point - anchor[k]));
        }
        both += run.sensor(roller, kThumbTip).state != SensorState::Free &&
                run.sensor(roller, kIndexTip).state != SensorState::Free;
    });
    record("holder_contacts_moved_m", anchor_moved);
    record("translation_m", held.translation);
    EXPECT_FALSE(roller_secure) << "the roller waits: the holder has it";
    EXPECT_GT(both, 3500) << "the roller's tips touched it for most of the rolls";
    // On the turn's axis: a turn about any other axis would drag them some 6 mm.
    EXPECT_LT(anchor_moved, 0.001);
    EXPECT_LT(held.translation, 0.0015);
    const Turns one = oneHandRoll(d, Torsor::Mean);
    for (std::size_t k = 0; k < 2; ++k) {
        const double ratio = glm::length(held.turn[k]) / glm::length(one.turn[k]);
        record("turn_ratio_" + std::to_string(k), ratio);
        record("turn_rad_" + std::to_string(k), glm::length(held.turn[k]));
        EXPECT_NEAR(ratio, 0.5, 0.05) << "roll " << k;
        EXPECT_GT(glm::dot(glm::normalize(held.turn[k]), glm::normalize(one.turn[k])), 0.999)
            << "about roll-sphere's axis, roll " << k;
        EXPECT_GT(glm::length(one.turn[k]), 0.3);
    }
}

INSTANTIATE_TEST_SUITE_P(Drives, RollHeld, kDrives, driveName);

// The half is the mean's: with the paper's sums (Torsor::Sum) the holder's zero displacements
// add nothing and the roll is roll-sphere's, within 5 %. Without the holder (a one-hand model)
// the roller alone turns it by the whole of roll-sphere's angle under the mean too.
TEST(RollHeldRules, TheHalfIsTheMeansShareOfTheHoldersStillContacts) {
    const Drive d{true, 0.0, false};
    {
        TwoHandRun run("roll-held", d);
        run.model().params.torsor = Torsor::Sum;
        const Turns held = rolls(run, 1.0, [] {});
        const Turns one = oneHandRoll(d, Torsor::Sum);
        for (std::size_t k = 0; k < 2; ++k) {
            EXPECT_NEAR(glm::length(held.turn[k]) / glm::length(one.turn[k]), 1.0, 0.05);
        }
    }
    {
        TwoHandRun alone("roll-held", d, Mode::Coupled, 1);
        const Turns held = rolls(alone, 1.0, [] {});
        const Turns one = oneHandRoll(d, Torsor::Mean);
        for (std::size_t k = 0; k < 2; ++k) {
            EXPECT_NEAR(glm::length(held.turn[k]) / glm::length(one.turn[k]), 1.0, 0.05);
        }
    }
}

// ---- the roles swapped -----------------------------------------------------------------

// A two-hand scenario mirrored (`side=left`) is the mirror image of the scripted one, tick for
// tick at device rates, with the hands swapped: hand h of the image plays the mirror of hand
// 1 - h. Object poses, every sensor's state and corrected centre, and who holds what.
TEST(TwoHandMirror, TheSwappedRolesAreTheMirrorImage) {
    for (const char* name : {"hand-over", "box-carry", "roll-held"}) {
        SCOPED_TRACE(name);
        TwoHandRun a(name, Drive{true, 0.0, false});
        TwoHandRun b(name, Drive{true, 0.0, true});
        int held = 0;
        while (a.time() < a.scenario_().duration()) {
            a.tick();
            b.tick();
            const Pose& pa = a.state().objects[0].world_from_object;
            const Pose& pb = b.state().objects[0].world_from_object;
            ASSERT_LT(glm::length(pb.position - mirrored(pa.position)), 1e-9) << a.time();
            ASSERT_LT(glm::length(vectorFromRotation(pb.orientation *
                                                     glm::conjugate(mirrored(pa).orientation))),
                      1e-9)
                << a.time();
            const ObjectResult& oa = a.result().objects[0];
            const ObjectResult& ob = b.result().objects[0];
            ASSERT_EQ(oa.grasp, ob.grasp) << a.time();
            if (oa.grasp == GraspState::SecureGrasp) {
                ASSERT_EQ(ob.hand, 1 - oa.hand) << a.time();
                ++held;
            }
            for (int h = 0; h < 2; ++h) {
                for (int s = 0; s < a.result().hands[static_cast<std::size_t>(h)].sensor_count;
                     ++s) {
                    const SensorResult& x = a.sensor(h, s);
                    const SensorResult& y = b.sensor(1 - h, s);
                    ASSERT_EQ(x.state, y.state) << "hand " << h << " sensor " << s;
                    ASSERT_LT(glm::length(y.corrected_centre - mirrored(x.corrected_centre)), 1e-9);
                }
            }
        }
        if (std::string_view(name) != "box-carry") {
            EXPECT_GT(held, 1000) << "a secure grasp, held by the mirrored hand";
        }
    }
}

} // namespace
} // namespace handd::model
