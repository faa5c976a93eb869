// Scenarios of two hands on one scene: a hand-over, a box carried between the palms, a roll.
#include "daemon/sim/two_hands.hpp"

#include <algorithm>
#include <cmath>

#include "daemon/sim/finger_scenarios.hpp"
#include "daemon/sim/mirror.hpp"
#include "daemon/sim/pinch.hpp"
#include "daemon/sim/placement.hpp"
#include "model/motion.hpp"

namespace handd::sim {

using model::Pose;
using model::Quat;
using model::Vec3;

namespace {

constexpr double kPi = 3.14159265358979323846;
// Each scenario's length; its parts are as long, so that they loop with it.
constexpr double kHandOver = 8.0;
constexpr double kBoxCarry = 9.0;
constexpr double kRollHeld = 10.5;

model::Object sphereAt(int id, const Pose& pose, double radius) {
    model::Object o;
    o.id = id;
    o.shape.kind = model::ShapeKind::Sphere;
    o.shape.radius = radius;
    o.world_from_object = pose;
    return o;
}

// The wrist pose that puts `pinch`'s object frame at world_from_object.
Pose wristFor(const Pinch& pinch, const Pose& world_from_object) {
    return world_from_object * Pose{pinch.centre, pinch.orientation}.inverse();
}

// A path key that moves the tracker by `world` (an offset in world, the path's are local).
PoseKey moved(double t, const Pose& base, const Vec3& world) {
    return PoseKey{t, glm::conjugate(base.orientation) * world, Vec3(0.0)};
}

void delay(std::vector<Key>& keys, double dt) {
    for (Key& k : keys) {
        k.t += dt;
    }
}

// Every sensor centre of a right hand at `world_from_wrist` in a few postures of a script.
std::vector<Vec3> sensorsOf(const model::HandGeometry& hand, const Pose& world_from_wrist,
                            std::initializer_list<model::JointAngles> postures) {
    std::vector<Vec3> out;
    for (const model::JointAngles& a : postures) {
        for (int s = 0; s < hand.sensor_count; ++s) {
            out.push_back(model::sensorCentre(hand, world_from_wrist, a, s));
        }
    }
    return out;
}

// The smallest distance between a right hand's sensors and the mirror images of another
// right hand's (the left hand that mirror() makes of it).
double closest(const std::vector<Vec3>& right, const std::vector<Vec3>& mirrored_left) {
    double best = 1e9;
    for (const Vec3& a : right) {
        for (const Vec3& b : mirrored_left) {
            best = std::min(best, glm::length(a - model::mirrored(b)));
        }
    }
    return best;
}

// The shortest turn taking unit u to unit v (not opposite).
Quat arc(const Vec3& u, const Vec3& v) {
    const Vec3 c = glm::cross(u, v);
    const double s = glm::length(c);
    if (s < 1e-12) {
        return Quat(1, 0, 0, 0);
    }
    return model::rotationFromVector(c * (std::atan2(s, glm::dot(u, v)) / s));
}

model::JointAngles posture(const Pinch& pinch, double open) {
    model::JointAngles a = pinch.angles;
    for (std::size_t j = 0; j < a.size(); ++j) {
        a[j] += open * pinch.open[j];
    }
    return a;
}

// The hand-over's meeting: the right hand's wrist when it holds the sphere on the world's
// x = 0 plane, where the left's pinch, the mirror image of the right's, holds it too. The
// right hand's orientation is searched for the pair of pinches whose sensors stay farthest
// apart, the right hand on the right (x > 0) and its pinch's axis at least 35° off x (so that
// the mirror image's tips are not the right's).
Pose meeting(const Pinch& pinch, const Vec3& centre) {
    const model::HandGeometry hand = model::HandGeometry::defaults();
    // Palm facing left, fingers forward (+y), thumb up (+z).
    const Quat facing_left = frameFromAxes(Vec3(0, 0, 1), Vec3(-1, 0, 0));
    Pose best{};
    double best_gap = -1.0;
    const model::JointAngles held = posture(pinch, -0.0025);
    for (int i = -6; i <= 6; ++i) {
        for (int j = -4; j <= 4; ++j) {
            for (int k = -6; k <= 6; ++k) {
                const Quat q = model::rotationFromVector(Vec3(0, 0, i * kPi / 24)) *
                               model::rotationFromVector(Vec3(j * kPi / 24, 0, 0)) *
                               model::rotationFromVector(Vec3(0, k * kPi / 24, 0)) * facing_left;
                const Pose sphere{centre, q * pinch.orientation};
                const Pose wrist = wristFor(pinch, sphere);
                const Vec3 axis = q * pinch.axis;
                if (wrist.position.x < centre.x + 0.03 || std::abs(axis.x) > 0.82) {
                    continue;
                }
                const std::vector<Vec3> s = sensorsOf(hand, wrist, {held});
                const double gap = closest(s, s);
                if (gap > best_gap) {
                    best_gap = gap;
                    best = wrist;
                }
            }
        }
    }
    return best;
}

// One hand's part of the hand-over, as a right hand at the meeting: it comes in from `out`
// (away from the other hand, square to its pinch's axis so that the open tips pass on either
// side of the sphere) from t_in to t_at, closes from t_close for 0.6 s, opens from t_open for
// 0.6 s and goes back out from t_leave to t_back.
std::unique_ptr<ScriptedScenario> handOverPart(const Pinch& pinch, const Pose& wrist,
                                               const Vec3& out, double t_in, double t_at,
                                               double t_close, double t_open, double t_leave,
                                               double t_back, double duration) {
    const PinchMotion m;
    auto s = std::make_unique<ScriptedScenario>();
    s->duration_ = duration;
    s->base_tracker = wrist;
    s->base_angles = pinch.angles;
    const double squeeze = -0.0025;
    s->tracks.push_back(
        {pinch.open,
         {{t_close, m.open}, {t_close + 0.6, squeeze}, {t_open, squeeze}, {t_open + 0.6, m.open}}});
    s->path = {moved(t_in, wrist, out), moved(t_at, wrist, Vec3(0.0)),
               moved(t_leave, wrist, Vec3(0.0)), moved(t_back, wrist, out)};
    return s;
}

} // namespace

std::unique_ptr<Scenario> handOver() {
    const Pinch& pinch = defaultHandPinch(PinchedObject{0.02, 0.0});
    const Vec3 centre(0.0, 0.30, 0.15);
    const Pose wrist = meeting(pinch, centre);
    const Vec3 axis = wrist.rotate(pinch.axis);
    const Vec3 x(1.0, 0.0, 0.0);
    const Vec3 out = 0.12 * glm::normalize(x - glm::dot(x, axis) * axis);
    auto s = std::make_unique<TwoHandScenario>();
    s->name_ = "hand-over";
    s->description_ = "The right hand's pinch holds a sphere securely and brings it to the left "
                      "hand, which pinches it too and takes it as the right lets go";
    // The right: closes on the sphere at once, brings it in, opens once the left holds too.
    s->hands_[0] = handOverPart(pinch, wrist, out, 1.0, 2.2, 0.0, 4.3, 5.0, 6.0, kHandOver);
    // The left (a right hand in the mirror world, then mirrored): comes in once the sphere is
    // there, closes, waits for the right to let go, carries it away and lets it go.
    s->hands_[1] = mirror(handOverPart(pinch, wrist, out, 2.2, 3.2, 3.3, 6.8, 5.2, 6.4, kHandOver));
    s->scene_.push_back(
        sphereAt(1, s->hands_[0]->worldFromTracker(0.0) * Pose{pinch.centre, pinch.orientation},
                 pinch.radius));
    s->duration_ = kHandOver;
    return s;
}

namespace {

// The box between the palms: 10 cm thick, its faces covering the palm sensors with a margin.
const Vec3 kBoxHalf(0.05, 0.045, 0.035);
constexpr double kBoxSqueeze = 0.010; // the deepest palm sensors' depth; the others' is 2 mm less
constexpr double kBoxLift = 0.12;

// Where along the fingers (wrist y) the box's centre goes so that the palm contacts' moments
// balance: a lift along the face turns the box by the mean of (arm x d) / |arm|², which is zero
// about the box's centre when the sum of arm.y / |arm|² over the palm sensors is (bisection;
// the sum falls as the centre moves distally).
double balancedCentre(const model::HandGeometry& hand) {
    const auto moment = [&](double c) {
        double sum = 0.0;
        for (int s = model::kFingerSensors; s < hand.sensor_count; ++s) {
            const Vec3& p = hand.sensors[static_cast<std::size_t>(s)].wrist_position;
            const Vec3 arm(kBoxHalf.x, p.y - c, p.x);
            sum += arm.y / glm::dot(arm, arm);
        }
        return sum;
    };
    double lo = 0.0;
    double hi = 0.2;
    for (int i = 0; i < 60; ++i) {
        const double mid = 0.5 * (lo + hi);
        (moment(mid) > 0.0 ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
}

// The right hand's part of box-carry, its palm facing the box's +x face, fingers forward and
// bent back, thumb up and out of the way: it closes 3 cm, squeezes, lifts, opens and goes
// back down. µ = speed × tau / depth: the lift's peak speed (1.5 × 12 cm / 4 s = 4.5 cm/s)
// against the shallowest palm sensor's 8 mm keeps µ near 0.28, below µmax = 0.5, so every
// palm contact holds all the way up.
std::unique_ptr<ScriptedScenario> boxPart(const Vec3& box_centre) {
    auto s = std::make_unique<ScriptedScenario>();
    s->duration_ = kBoxCarry;
    s->palm_sensors_ = true;
    for (int f = model::kIndex; f <= model::kLittle; ++f) {
        s->base_angles[static_cast<std::size_t>(model::jointIndex(f, model::kFlex0))] = -0.3;
    }
    s->base_angles[static_cast<std::size_t>(model::jointIndex(model::kThumb, model::kFlex0))] =
        -0.5;
    // The deepest palm sensors sit 12 mm palmar of the wrist, their surface 20 mm.
    const double touch = kBoxHalf.x + 0.012 + 0.008;
    const double gap = 0.03;
    s->base_tracker =
        Pose{Vec3(box_centre.x + touch + gap,
                  box_centre.y - balancedCentre(model::HandGeometry::defaults(true)), box_centre.z),
             frameFromAxes(Vec3(0, 0, 1), Vec3(-1, 0, 0))};
    const Pose& b = s->base_tracker;
    const Vec3 in(-(gap + kBoxSqueeze), 0.0, 0.0);
    const Vec3 up(0.0, 0.0, kBoxLift);
    s->path = {moved(0.0, b, Vec3(0.0)), moved(0.3, b, Vec3(0.0)), moved(1.3, b, in),
               moved(1.6, b, in),        moved(5.6, b, in + up),   moved(6.0, b, in + up),
               moved(6.8, b, up),        moved(7.0, b, up),        moved(8.5, b, Vec3(0.0))};
    return s;
}

} // namespace

std::unique_ptr<Scenario> boxCarry() {
    const Vec3 centre(0.0, 0.35, 0.10);
    auto s = std::make_unique<TwoHandScenario>();
    s->name_ = "box-carry";
    s->description_ = "Two palms squeeze a box and lift it 12 cm without a grasp; they open and "
                      "it stays where they left it";
    s->hands_[0] = boxPart(centre);
    s->hands_[1] = mirror(boxPart(model::mirrored(centre)));
    model::Object box;
    box.id = 1;
    box.shape.kind = model::ShapeKind::Box;
    box.shape.half_extents = kBoxHalf;
    box.world_from_object.position = centre;
    s->scene_.push_back(box);
    s->duration_ = kBoxCarry;
    return s;
}

std::unique_ptr<Scenario> rollHeld() {
    const Pinch& pinch = defaultHandPinch(PinchedObject{0.025, 0.0});
    const PinchMotion m;
    constexpr double kStart = 1.0; // the right's roll-sphere starts once the left holds
    auto right = pinchAndRoll(pinch);
    for (JointTrack& track : right->tracks) {
        delay(track.keys, kStart);
    }
    right->duration_ = kRollHeld;
    // The sphere turns about the right pinch's z (axis x tangent); the left's pinch holds it at
    // the poles of that axis, where a turn about it moves nothing. In the mirror world (the left
    // is a right hand there, mirrored), it is placed about the axis for the pair of hands whose
    // sensors stay farthest apart.
    const model::HandGeometry hand = model::HandGeometry::defaults();
    const Vec3 centre = pinch.centre;
    const Vec3 turn_axis = pinch.orientation * Vec3(0.0, 0.0, 1.0);
    const std::vector<Vec3> rolling =
        sensorsOf(hand, Pose{}, {posture(pinch, m.squeeze), posture(pinch, m.open)});
    const model::JointAngles held = posture(pinch, -0.0025);
    Pose holder{};
    double best_gap = -1.0;
    for (const double sense : {1.0, -1.0}) {
        const Vec3 target = sense * model::mirrored(turn_axis);
        const Quat onto = arc(pinch.axis, target);
        for (int i = 0; i < 24; ++i) {
            const Quat q = model::rotationFromVector(target * (i * kPi / 12)) * onto;
            const Pose wrist{model::mirrored(centre) - q * pinch.centre, q};
            const double gap = closest(rolling, sensorsOf(hand, wrist, {held}));
            if (gap > best_gap) {
                best_gap = gap;
                holder = wrist;
            }
        }
    }
    auto left = std::make_unique<ScriptedScenario>();
    left->duration_ = kRollHeld;
    left->base_tracker = holder;
    left->base_angles = pinch.angles;
    left->tracks.push_back(
        {pinch.open, {{0.0, m.open}, {0.8, -0.0025}, {9.6, -0.0025}, {10.2, m.open}}});

    auto s = std::make_unique<TwoHandScenario>();
    s->name_ = "roll-held";
    s->description_ = "The left hand's pinch holds a sphere at the poles of an axis; the right "
                      "hand's thumb and index roll it about that axis, twice, as in roll-sphere";
    s->hands_[0] = std::move(right);
    s->hands_[1] = mirror(std::move(left));
    s->scene_.push_back(sphereAt(1, Pose{centre, Quat(1, 0, 0, 0)}, pinch.radius));
    s->duration_ = kRollHeld;
    return s;
}

} // namespace handd::sim
