// A root find on one flexion joint: the sensor's circle, the sweep to tangency, its refinement.
// Only model/posture.cpp includes it: the posture correction's hot loop, inlined there.
#pragma once

#include <algorithm>
#include <cmath>
#include <new>

#include "model/hand.hpp"
#include "model/shape.hpp"

namespace handd::model::joint_search {

using Frames = std::array<Pose, kSegmentsPerFinger + 1>;

constexpr double kStep = 0.025;    // rad: bracketing step of the root finds (~1 mm at 5 cm)
constexpr int kMaxBisections = 60; // refinement steps, a bound never met in practice
// A sweep covers at most one full turn (past it the sensor only retraces its circle), in at
// most kMaxSweepSteps steps: a bound on the loop whatever the limits (even +-1e300 or NaN).
constexpr double kFullTurn = 6.283185307179586;
constexpr int kMaxSweepSteps = static_cast<int>(kFullTurn / kStep) + 2;

// The objects one sensor is corrected out of: the ones it is attached to, or for a FREE
// sensor the ones it penetrates. Its clearance is the smallest over them, so unfolding stops
// only once it is clear of every one, and folding stops at the first it meets.
// Each object's inverse pose is taken once: a root find queries the same few objects a
// dozen times (signedDistance() computes the same inverse, so the distances are the same).
// Only the first `count` entries are ever set or read, so the rest are left unconstructed
// (15 sets a tick, each zeroing 200 bytes, were some 500 instructions a contact15 step).
struct ObjectSet {
    union Inverse {
        Inverse() {} // constructs nothing: add() does
        Pose pose;
    };
    std::array<const Object*, kMaxContactsPerSensor> objects;
    std::array<Inverse, kMaxContactsPerSensor> inverse;
    int count = 0;

    void add(const Object& o) {
        if (count < kMaxContactsPerSensor) {
            ::new (&inverse[static_cast<std::size_t>(count)].pose)
                Pose(o.world_from_object.inverse());
            objects[static_cast<std::size_t>(count++)] = &o;
        }
    }
    const Pose& objectFromWorld(int i) const { return inverse[static_cast<std::size_t>(i)].pose; }
    double distanceTo(int i, const Vec3& x) const {
        return signedDistanceLocal(objects[static_cast<std::size_t>(i)]->shape,
                                   objectFromWorld(i).apply(x));
    }
    double distance(const Vec3& x) const {
        double d = distanceTo(0, x);
        for (int i = 1; i < count; ++i) {
            d = std::min(d, distanceTo(i, x));
        }
        return d;
    }
};

// Everything a root find on one flexion joint of one finger needs. Turning that joint
// moves the sensor on a circle fixed by the frames of the moment: in each object's frame the
// sensor is at centre + cos(t) u + sin(t) w for a turn t, so an evaluation is a sin and cos,
// two multiply-adds and a distance, instead of the finger's chain or two rotations.
struct JointSearch {
    struct Circle {
        Vec3 centre; // the sensor's circle, in one object's frame
        Vec3 u;
        Vec3 w;
    };
    const ObjectSet& objects;
    double radius;
    double theta0 = 0.0;
    double arm = 0.0;                                  // the sensor's distance from the joint axis
    std::array<Circle, kMaxContactsPerSensor> circles; // the first objects.count set

    JointSearch(const ObjectSet& set, double r, const Frames& frames, int segment,
                int sensor_segment, double angle)
        : objects(set)
        , radius(r)
        , theta0(angle) {
        // The sensor sits at the end of its segment, v = (0, length, 0) in the joint's frame,
        // and turns about local x: (0, c l, s l) = a + c b + s d with a the joint, b and d its
        // frame's y and z axes times l.
        const Pose& joint = frames[segment];
        const Vec3 end = frames[sensor_segment + 1].position - joint.position;
        arm = glm::length(end);
        const Quat& q = joint.orientation;
        const Vec3 a = joint.position;
        const Vec3 b =
            arm * Vec3{2.0 * (q.x * q.y - q.w * q.z), 1.0 - 2.0 * (q.x * q.x + q.z * q.z),
                       2.0 * (q.y * q.z + q.w * q.x)};
        const Vec3 d = arm * Vec3{2.0 * (q.x * q.z + q.w * q.y), 2.0 * (q.y * q.z - q.w * q.x),
                                  1.0 - 2.0 * (q.x * q.x + q.y * q.y)};
        for (int i = 0; i < set.count; ++i) {
            const Pose& from_world = set.objectFromWorld(i);
            circles[static_cast<std::size_t>(i)] =
                Circle{from_world.apply(a), from_world.rotate(b), from_world.rotate(d)};
        }
    }

    // The largest turn that cannot cross tangency from a gap g: the sensor runs on a circle
    // of radius `arm` and a distance changes no faster than the point moving it.
    double safeTurn(double g) const { return arm > 0.0 ? std::abs(g) / arm : 0.0; }

    // phi - r of the sensor with the joint at `theta`: the smallest over the objects.
    double gap(JointAngles& /*angles*/, int /*joint*/, double theta) const {
        const double c = std::cos(theta - theta0);
        const double s = std::sin(theta - theta0);
        double d = 0.0;
        for (int i = 0; i < objects.count; ++i) {
            const Circle& k = circles[static_cast<std::size_t>(i)];
            const double here = signedDistanceLocal(
                objects.objects[static_cast<std::size_t>(i)]->shape, k.centre + c * k.u + s * k.w);
            d = i == 0 ? here : std::min(d, here);
        }
        return d - radius;
    }
};

// Can a root find from `start` move at all towards `limit`? Not at or past it, nor towards a
// limit that is no number: tangentAngle() then returns `start`, so a caller need not build
// its search.
inline bool canTurn(double start, double limit, bool to_outside) {
    return to_outside ? start - limit > 0.0 : limit - start > 0.0;
}

// Moves joint `joint` from its current angle towards `limit` and returns the first angle
// where the gap reaches the sign wanted (>= 0 when unfolding out of the object, <= 0 when
// folding onto it), refined to tangency on the non-penetrating side.
// found = false when no sign change exists before the limit (unfolding then returns the
// least penetrating angle swept, folding the start).
// g_start: the gap at the start, which the caller has (its distance query at the sensor).
inline double tangentAngle(const JointSearch& s, JointAngles& angles, int joint, double limit,
                           bool to_outside, double tolerance, double g_start, bool& found) {
    const double start = angles[joint];
    // Unfolding decreases the angle, folding increases it; a joint already at or past the
    // limit in that direction stays where it is.
    const double dir = to_outside ? -1.0 : 1.0;
    found = false;
    if (!canTurn(start, limit, to_outside)) {
        return start;
    }
    limit = dir > 0.0 ? std::min(limit, start + kFullTurn) : std::max(limit, start - kFullTurn);
    auto reached = [to_outside](double g) { return to_outside ? g >= 0.0 : g <= 0.0; };
    double prev = start;
    double g_prev = g_start;
    double next = start;
    double g_next = g_prev;
    // Unfolding that cannot free the sensor keeps the least penetrating angle swept: the gap
    // need not grow monotonically up to the limit, and going deeper would defeat the purpose.
    double best = start;
    double best_gap = g_prev;
    for (int steps = 0; next != limit && steps < kMaxSweepSteps; ++steps) {
        // Sphere-tracing along the arc: far from tangency take the long safe turn.
        const double turn = std::max(kStep, s.safeTurn(g_prev));
        next = dir > 0.0 ? std::min(prev + turn, limit) : std::max(prev - turn, limit);
        g_next = s.gap(angles, joint, next);
        if (reached(g_next)) {
            found = true;
            break;
        }
        if (g_next > best_gap) {
            best_gap = g_next;
            best = next;
        }
        prev = next;
        g_prev = g_next;
    }
    if (!found) {
        return to_outside ? best : start;
    }
    // Bracket [inside (gap < 0), outside (gap >= 0)]; the answer is the outside end.
    double inside = to_outside ? prev : next;
    double g_in = to_outside ? g_prev : g_next;
    double outside = to_outside ? next : prev;
    double g_out = to_outside ? g_next : g_prev;
    if (g_in >= 0.0) {
        return inside; // folding landed exactly on tangency
    }
    // Regula falsi with the Illinois weighting: the gap is smooth along the arc, so this
    // converges in a few evaluations where bisection needs a dozen.
    double w_in = g_in;
    double w_out = g_out;
    int side = 0;
    for (int i = 0; i < kMaxBisections && g_out > tolerance; ++i) {
        double mid = outside - w_out * (outside - inside) / (w_out - w_in);
        if (!(mid > std::min(inside, outside) && mid < std::max(inside, outside))) {
            mid = 0.5 * (inside + outside);
        }
        const double gm = s.gap(angles, joint, mid);
        if (gm >= 0.0) {
            outside = mid;
            g_out = w_out = gm;
            w_in *= side == 1 ? 0.5 : 1.0;
            side = 1;
        } else {
            inside = mid;
            w_in = gm;
            w_out *= side == -1 ? 0.5 : 1.0;
            side = -1;
        }
    }
    return outside;
}

} // namespace handd::model::joint_search
