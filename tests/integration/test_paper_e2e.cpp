// The paper's behaviours end to end: the real handd on its simulated devices (sample threads at
// their rates, raw channels through the calibration, samples held between ticks, the real
// loop), every published frame recorded, measured from the frames alone.
#include <algorithm>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/integration/frame_analysis.hpp"

using namespace handd::testing;
using handd::v1::Frame;

namespace {

constexpr int kThumbTip = 2;
constexpr int kIndexTip = 5;

// Runs handd on one scenario for `seconds` with extra flags; its frames.
std::vector<Frame> play(const std::string& name, const std::string& spec, double seconds,
                        const std::string& extra = "--mode contact") {
    const std::string dir = ::testing::TempDir();
    const std::string frames = dir + name + ".frames", log = dir + name + ".log";
    const std::string args = "--glove '" + spec + "' --tracker '" + spec + "' " + extra +
                             " --duration " + std::to_string(seconds) + " --record-frames " +
                             frames + " --listen unix:" + dir + name + ".sock";
    const int status = runHandd(args, log);
    EXPECT_EQ(status, 0) << slurp(log);
    return status == 0 ? readFrames(frames) : std::vector<Frame>{};
}

// Of the frames in which either tip touches, the share in which both do.
double bothOfEither(const std::vector<Frame>& frames) {
    int either = 0, both = 0;
    for (const Frame& f : frames) {
        const bool a = touching(f.sensors(kIndexTip)), b = touching(f.sensors(kThumbTip));
        either += a || b;
        both += a && b;
    }
    return either > 0 ? static_cast<double>(both) / either : 0.0;
}

V3 position(const Frame& f, int object = 0) {
    return of(f.objects(object).world_from_object().position());
}

// The largest distance of object 0 from where it started, over the run.
double wandered(const std::vector<Frame>& frames) {
    double most = 0.0;
    for (const Frame& f : frames)
        most = std::max(most, norm(position(f) - position(frames.front())));
    return most;
}

struct Turn {
    V3 rotation; // the object's, over the grip
    V3 no_slip;  // what rolling without slip between the tips gives, for radius R
    double angle() const { return norm(rotation); }
};

// Every grip of the thumb and index tips of at least half a second, and the turn in it.
std::vector<Turn> turns(const std::vector<Frame>& frames, double radius) {
    std::vector<Turn> out;
    for (const Window& w : grips(frames, kIndexTip, kThumbTip, 500)) {
        const auto& from = frames[w.begin].objects(0).world_from_object().orientation();
        const auto& to = frames[w.end - 1].objects(0).world_from_object().orientation();
        out.push_back(
            {turned(from, to), (1.0 / radius) * noSlipRolled(frames, w, kIndexTip, kThumbTip)});
    }
    return out;
}

void expectNoSlipRolls(const std::vector<Turn>& rolls, std::size_t count) {
    ASSERT_GE(rolls.size(), count);
    for (const Turn& t : rolls) {
        EXPECT_GE(t.angle(), 0.3);
        EXPECT_NEAR(t.angle(), norm(t.no_slip), 0.25 * norm(t.no_slip));
        EXPECT_GT(dot(unit(t.rotation), unit(t.no_slip)), 0.95);
    }
}

} // namespace

// Fig. 13 as a user sees it: both tips hold the sphere through each roll and it turns about
// the axis their motion gives, at the no-slip rate, hardly moving.
TEST(PaperE2e, RollSphereBothTipsHoldAndTheSphereRollsWithoutSlip) {
    const std::vector<Frame> frames = play("e2e_roll", "sim:roll-sphere", 7.5);
    ASSERT_GT(frames.size(), 3000u);
    EXPECT_GE(bothOfEither(frames), 0.9);
    expectNoSlipRolls(turns(frames, 0.025), 2);
    EXPECT_LT(wandered(frames), 0.003);
}

// Fig. 12: the cylinder turns about its own axis (its local z, which such a turn leaves put).
TEST(PaperE2e, OrientCylinderTurnsAboutItsOwnAxis) {
    const std::vector<Frame> frames = play("e2e_cylinder", "sim:orient-cylinder", 3.5);
    ASSERT_GT(frames.size(), 1500u);
    EXPECT_GE(bothOfEither(frames), 0.9);
    const std::vector<Turn> rolls = turns(frames, 0.012);
    expectNoSlipRolls(rolls, 1);
    const V3 axis = rotated(frames.front().objects(0).world_from_object().orientation(), {0, 0, 1});
    for (const Turn& t : rolls) {
        EXPECT_GT(std::abs(dot(unit(t.rotation), axis)), 0.98);
    }
    EXPECT_LT(wandered(frames), 0.003);
}

// A pinch moved sideways carries the sphere as far as the fingers go.
TEST(PaperE2e, PinchTranslateCarriesTheSphereOneToOne) {
    const std::vector<Frame> frames = play("e2e_translate", "sim:pinch-translate", 3.0);
    const auto tip = [](const Frame& f, int s) { return of(f.sensors(s).measured_centre()); };
    // The grip in which the fingers travel farthest (a loaded machine may split a grip).
    V3 fingers, moved;
    for (const Window& w : grips(frames, kIndexTip, kThumbTip, 300)) {
        const Frame& a = frames[w.begin];
        const Frame& b = frames[w.end - 1];
        const V3 f =
            0.5 * (tip(b, kIndexTip) - tip(a, kIndexTip) + tip(b, kThumbTip) - tip(a, kThumbTip));
        if (norm(f) > norm(fingers)) {
            fingers = f;
            moved = position(b) - position(a);
        }
    }
    ASSERT_GT(norm(fingers), 0.007) << "the grip covers most of the 10 mm travel";
    EXPECT_NEAR(norm(moved), norm(fingers), 0.05 * norm(fingers));
    EXPECT_GT(dot(unit(moved), unit(fingers)), 0.99);
}

// The box moves only while the finger presses it, and is never pulled back.
TEST(PaperE2e, PressedBoxMovesOnlyWhilePressedAndNeverBack) {
    // Shorter than the scenario's 4 s, so the looping scene is not reloaded meanwhile.
    const std::vector<Frame> frames = play("e2e_press", "sim:press-release", 3.6);
    ASSERT_GT(frames.size(), 1500u);
    const V3 start = position(frames.front());
    double pushed = 0.0;
    bool pressed = false;
    for (std::size_t k = 1; k < frames.size(); ++k) {
        const bool touch =
            touching(frames[k].sensors(kIndexTip)) || touching(frames[k - 1].sensors(kIndexTip));
        const V3 step = position(frames[k]) - position(frames[k - 1]);
        if (!touch) {
            ASSERT_EQ(norm(step), 0.0) << "moved untouched at t=" << frames[k].time_s();
        }
        // The pressed face's outward normal is the box's local +z: pushing is along -z. A
        // holding contact also drags the box along the face, never against its normal.
        const V3 push =
            rotated(frames[k - 1].objects(0).world_from_object().orientation(), {0, 0, -1});
        ASSERT_GE(dot(step, push), -1e-7) << "pulled back at t=" << frames[k].time_s();
        pushed = std::max(pushed, norm(position(frames[k]) - start));
        pressed = pressed || touch;
    }
    EXPECT_TRUE(pressed);
    EXPECT_GT(pushed, 0.005);
    EXPECT_FALSE(touching(frames.back().sensors(kIndexTip)));
}

// One fingertip on the seam of two boxes is kept out of both and pushes both.
TEST(PaperE2e, OneFingertipPushesTwoBoxes) {
    const std::vector<Frame> frames = play("e2e_two_boxes", "sim:press-two-boxes", 3.6);
    ASSERT_GT(frames.size(), 1500u);
    ASSERT_EQ(frames.front().objects_size(), 2);
    int both = 0;
    double worst_residual = 0.0;
    for (const Frame& f : frames) {
        const auto& tip = f.sensors(kIndexTip);
        if (touching(tip) && tip.also_size() == 1 && tip.also(0).object_id() != tip.object_id())
            ++both;
        if (!tip.limit_reached())
            worst_residual = std::max(worst_residual, tip.residual_penetration());
    }
    EXPECT_GT(both, 500);
    EXPECT_LE(worst_residual, 0.0005);
    for (int o = 0; o < 2; ++o) {
        EXPECT_GT(norm(position(frames.back(), o) - position(frames.front(), o)), 0.005) << o;
    }
}

// In a secure grasp the sphere travels with the wrist, its pose in the wrist frame kept; the
// grasp is secure 150 ms after thumb and index hold it, released 50 ms after they let go.
TEST(PaperE2e, GraspAndCarryKeepsTheSphereInTheWristFrame) {
    const std::vector<Frame> frames =
        play("e2e_carry", "sim:grasp-and-carry", 5.6, "--mode coupled");
    ASSERT_GT(frames.size(), 2500u);
    const auto holds = [](const Frame& f) {
        bool thumb = false, finger = false;
        for (int s = 0; s < 15; ++s)
            if (touching(f.sensors(s)))
                (s < 3 ? thumb : finger) = true;
        return thumb && finger;
    };
    const auto secure = [](const Frame& f) {
        return f.objects(0).grasp() == handd::v1::GRASP_STATE_SECURE_GRASP;
    };
    std::size_t held_at = 0, secure_at = 0, lost_at = 0, released_at = 0;
    for (std::size_t k = 1; k < frames.size(); ++k) {
        if (!held_at && holds(frames[k]))
            held_at = k;
        if (held_at && !secure_at && secure(frames[k]))
            secure_at = k;
        if (secure_at && !lost_at && !holds(frames[k]))
            lost_at = k;
        if (lost_at && !released_at && !secure(frames[k]))
            released_at = k;
    }
    ASSERT_TRUE(held_at && secure_at && lost_at && released_at);
    const double period = 0.010 + 0.002; // the glove's, and a tick either side
    EXPECT_NEAR(frames[secure_at].time_s() - frames[held_at].time_s(), 0.150, period);
    EXPECT_NEAR(frames[released_at].time_s() - frames[lost_at].time_s(), 0.050, period);
    const auto wrist = [](const Frame& f) -> const handd::v1::Pose& {
        return f.measured().world_from_wrist();
    };
    const V3 in_hand = inFrame(wrist(frames[secure_at]), position(frames[secure_at]));
    const auto& q0 = frames[secure_at].objects(0).world_from_object().orientation();
    const auto& w0 = wrist(frames[secure_at]).orientation();
    double worst = 0.0, worst_turn = 0.0, carried = 0.0;
    for (std::size_t k = secure_at; k < released_at; ++k) {
        worst = std::max(worst, norm(inFrame(wrist(frames[k]), position(frames[k])) - in_hand));
        // The sphere's turn relative to the wrist's turn since the grasp became secure.
        const V3 object_turn = turned(q0, frames[k].objects(0).world_from_object().orientation());
        const V3 wrist_turn = turned(w0, wrist(frames[k]).orientation());
        worst_turn = std::max(worst_turn, norm(object_turn - wrist_turn));
        carried = std::max(carried, norm(position(frames[k]) - position(frames[secure_at])));
    }
    EXPECT_GT(carried, 0.03) << "the wrist carried it (10 cm and 0.6 rad at the wrist)";
    EXPECT_LE(worst, 0.001);
    EXPECT_LE(worst_turn, 0.02);
}

// The same roll at a 50 Hz and a 500 Hz glove (tracker too): the same turn, within 15 %.
TEST(PaperE2e, RollTurnsTheSameAtAnyDeviceRate) {
    std::vector<double> first;
    for (const char* rates : {"?glove_hz=50&tracker_hz=50", "?glove_hz=500&tracker_hz=500"}) {
        const std::string name = std::string("e2e_rate_") + (rates[10] == '5' ? "50" : "500");
        const std::vector<Frame> frames =
            play(name + (first.empty() ? "_a" : "_b"), std::string("sim:roll-sphere") + rates, 3.2);
        const std::vector<Turn> rolls = turns(frames, 0.025);
        ASSERT_FALSE(rolls.empty()) << rates;
        first.push_back(rolls[0].angle());
    }
    EXPECT_NEAR(first[1], first[0], 0.15 * first[0]);
}

// The left hand plays the mirror image: the sphere turns the mirror way.
TEST(PaperE2e, LeftHandRollIsTheMirrorImage) {
    const std::vector<Frame> right = play("e2e_right", "sim:roll-sphere", 3.2);
    const std::vector<Frame> left = play("e2e_left", "sim:roll-sphere?side=left", 3.2);
    ASSERT_FALSE(right.empty());
    ASSERT_FALSE(left.empty());
    const V3 r0 = position(right.front()), l0 = position(left.front());
    EXPECT_LT(norm(mirroredPoint(r0) - l0), 1e-12) << "the scene is mirrored";
    const std::vector<Turn> r = turns(right, 0.025), l = turns(left, 0.025);
    ASSERT_FALSE(r.empty());
    ASSERT_FALSE(l.empty());
    const V3 mirror = mirroredAxial(r[0].rotation);
    EXPECT_LT(norm(l[0].rotation - mirror), 0.1 * norm(mirror));
}

namespace {

// The frames' window [from, to) seconds.
Window during(const std::vector<Frame>& frames, double from, double to) {
    Window w{frames.size(), frames.size()};
    for (std::size_t k = 0; k < frames.size(); ++k) {
        if (w.begin == frames.size() && frames[k].time_s() >= from)
            w.begin = k;
        if (frames[k].time_s() < to)
            w.end = k + 1;
    }
    return w;
}

V3 turnIn(const std::vector<Frame>& frames, Window w) {
    return turned(frames[w.begin].objects(0).world_from_object().orientation(),
                  frames[w.end - 1].objects(0).world_from_object().orientation());
}

} // namespace

// µ over tau: the fast stroke (10 mm in 0.15 s) slides over the sphere, which hardly turns;
// the slow one (10 mm in 1.5 s) holds and rolls it on the thumb at the no-slip rate.
TEST(PaperE2e, SlideSphereFastStrokeSlidesSlowStrokeRolls) {
    const std::vector<Frame> frames = play("e2e_slide", "sim:slide-sphere", 5.8);
    ASSERT_GT(frames.size(), 2500u);
    const Window fast = during(frames, 1.15, 1.5), slow = during(frames, 3.8, 5.4);
    ASSERT_LT(fast.begin, fast.end);
    ASSERT_LT(slow.begin, slow.end);
    int sliding = 0;
    for (std::size_t k = fast.begin; k < fast.end; ++k)
        sliding += frames[k].sensors(kIndexTip).state() == handd::v1::SENSOR_STATE_CORRECTION;
    EXPECT_GT(sliding, 50) << "the fast stroke slides";
    const double fast_no_slip =
        norm((1.0 / 0.025) * noSlipRolled(frames, fast, kIndexTip, kThumbTip));
    const double slow_no_slip =
        norm((1.0 / 0.025) * noSlipRolled(frames, slow, kIndexTip, kThumbTip));
    ASSERT_GT(fast_no_slip, 0.15); // one tip moving 10 mm: 10 / 2R
    ASSERT_GT(slow_no_slip, 0.15);
    EXPECT_LT(norm(turnIn(frames, fast)), 0.3 * fast_no_slip);
    EXPECT_NEAR(norm(turnIn(frames, slow)), slow_no_slip, 0.25 * slow_no_slip);
}

// Tips resting deep inside a sphere and not moving move nothing, frame after frame.
TEST(PaperE2e, StillHandMovesNothing) {
    const std::vector<Frame> frames = play("e2e_still", "sim:still-hand", 1.0);
    ASSERT_GT(frames.size(), 500u);
    const std::string start = frames.front().objects(0).world_from_object().SerializeAsString();
    for (const Frame& f : frames) {
        // From the first glove sample on (the first frames may precede it).
        if (f.time_s() > 0.05) {
            ASSERT_TRUE(touching(f.sensors(kIndexTip)) && touching(f.sensors(kThumbTip)))
                << "t=" << f.time_s();
        }
        ASSERT_EQ(f.objects(0).world_from_object().SerializeAsString(), start)
            << "t=" << f.time_s();
    }
}
