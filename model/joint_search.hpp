// A root find on one flexion joint: the sensor's circle, the closed form or a sweep and refinement.
// refinement. Only model/posture.cpp includes it: the posture correction's hot loop, inlined there.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <new>

#include "model/circle_roots.hpp"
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
// Each object's inverse pose is taken once (a pass's InverseMemo): a root find queries the same
// few objects a dozen times, and the pass's sensors mostly the same one (signedDistance()
// computes the same inverse, so the distances are the same).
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

    void add(const Object& o, InverseMemo& memo) {
        if (count < kMaxContactsPerSensor) {
            ::new (&inverse[static_cast<std::size_t>(count)].pose) Pose(memo.of(o));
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
    double gap(double theta) const {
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
// limit that is no number: a TangentSearch then ends at once at `start`, so a caller need not
// build its search.
inline bool canTurn(double start, double limit, bool to_outside) {
    return to_outside ? start - limit > 0.0 : limit - start > 0.0;
}

// One root find: moves a joint from `start` towards `limit` and ends at the first angle where
// the gap reaches the sign wanted (>= 0 when unfolding out of the object, <= 0 when folding
// onto it), on the non-penetrating side of tangency. found() is false when no sign change
// exists before the limit (unfolding then ends at the least penetrating angle, folding at the
// start). g_start: the gap at the start, which the caller has (its distance query at the
// sensor).
// Against one sphere or one box face the answer is the closed form's (circle_roots.hpp),
// tolerance / 2 clear, and start() ends the search. Otherwise a sweep brackets the crossing and
// regula falsi refines it to within the tolerance, resumably: each advance() takes one
// evaluation of the gap. Each evaluation waits on the one before (a sin and cos, a distance, a
// division), so a root find alone leaves the processor idle most of its time; the fingers'
// root finds are independent of one another, and taking their evaluations in turn lets it
// overlap their chains. Every value is the same as when one search runs alone.
class TangentSearch {
public:
    void start(const JointSearch& s, double start, double limit, bool to_outside, double tolerance,
               double g_start) {
        search_ = &s;
        start_ = start;
        to_outside_ = to_outside;
        tolerance_ = tolerance;
        found_ = false;
        result_ = start;
        end_gap_ = -std::numeric_limits<double>::infinity();
        phase_ = Phase::Done;
        // Unfolding decreases the angle, folding increases it; a joint already at or past
        // the limit in that direction stays where it is.
        if (!canTurn(start, limit, to_outside)) {
            return;
        }
        limit_ =
            to_outside ? std::max(limit, start - kFullTurn) : std::min(limit, start + kFullTurn);
        if (closedForm(s, to_outside, std::abs(limit_ - start), g_start)) {
            return;
        }
        prev_ = start;
        g_prev_ = g_start;
        next_ = start;
        g_next_ = g_prev_;
        // Unfolding that cannot free the sensor keeps the least penetrating angle swept: the
        // gap need not grow monotonically up to the limit, and going deeper would defeat
        // the purpose.
        best_ = start;
        best_gap_ = g_prev_;
        steps_ = 0;
        phase_ = Phase::Sweep;
        sweepOrEnd();
    }
    bool done() const { return phase_ == Phase::Done; }
    bool found() const { return found_; }
    double angle() const { return result_; }
    // Once found(): the gap at angle() as the search has it along the circle (the closed form's
    // clearance, the sweep's last evaluation there).
    double endGap() const { return end_gap_; }

    // One evaluation; only while !done().
    void advance() {
        if (phase_ == Phase::Sweep) {
            // Sphere-tracing along the arc: far from tangency take the long safe turn.
            const double turn = std::max(kStep, search_->safeTurn(g_prev_));
            next_ = to_outside_ ? std::max(prev_ - turn, limit_) : std::min(prev_ + turn, limit_);
            g_next_ = search_->gap(next_);
            if (reached(g_next_)) {
                found_ = true;
                bracket();
                return;
            }
            if (g_next_ > best_gap_) {
                best_gap_ = g_next_;
                best_ = next_;
            }
            prev_ = next_;
            g_prev_ = g_next_;
            ++steps_;
            sweepOrEnd();
            return;
        }
        // Regula falsi with the Illinois weighting: the gap is smooth along the arc, so this
        // converges in a few evaluations where bisection needs a dozen.
        double mid = outside_ - w_out_ * (outside_ - inside_) / (w_out_ - w_in_);
        if (!(mid > std::min(inside_, outside_) && mid < std::max(inside_, outside_))) {
            mid = 0.5 * (inside_ + outside_);
        }
        const double gm = search_->gap(mid);
        if (gm >= 0.0) {
            outside_ = mid;
            g_out_ = w_out_ = gm;
            w_in_ *= side_ == 1 ? 0.5 : 1.0;
            side_ = 1;
        } else {
            inside_ = mid;
            w_in_ = gm;
            w_out_ *= side_ == -1 ? 0.5 : 1.0;
            side_ = -1;
        }
        ++refinements_;
        refineOrEnd();
    }

private:
    enum class Phase : unsigned char { Sweep, Refine, Done };

    // One object, a sphere or a box's face: the answer at once, `tolerance_` / 2 clear (the
    // middle of what the refinement would give, [0, tolerance]). False: sweep.
    bool closedForm(const JointSearch& s, bool to_outside, double span, double g_start) {
        if (s.objects.count != 1) {
            return false;
        }
        const JointSearch::Circle& k = s.circles[0];
        // Unfolding turns the joint back: the circle's sine changes sign.
        const circle_roots::Arc arc{k.centre, k.u, to_outside ? -k.w : k.w, s.arm, span};
        const Shape& shape = s.objects.objects[0]->shape;
        const circle_roots::Answer a =
            to_outside ? circle_roots::leave(shape, s.radius, arc, 0.5 * tolerance_, g_start)
                       : circle_roots::meet(shape, s.radius, arc, 0.5 * tolerance_, g_start);
        if (a.outcome == circle_roots::Outcome::Unknown) {
            return false;
        }
        found_ = a.outcome == circle_roots::Outcome::Reached;
        // A fold that stays put (within the clearance at the start) keeps the start's gap.
        end_gap_ = a.s == 0.0 ? g_start : 0.5 * tolerance_;
        // s <= span, but start - span may round past the limit.
        result_ = to_outside ? std::max(start_ - a.s, limit_) : std::min(start_ + a.s, limit_);
        return true;
    }

    bool reached(double g) const { return to_outside_ ? g >= 0.0 : g <= 0.0; }
    void sweepOrEnd() {
        if (!(next_ != limit_ && steps_ < kMaxSweepSteps)) {
            result_ = to_outside_ ? best_ : start_;
            phase_ = Phase::Done;
        }
    }
    // Bracket [inside (gap < 0), outside (gap >= 0)]; the answer is the outside end.
    void bracket() {
        inside_ = to_outside_ ? prev_ : next_;
        const double g_in = to_outside_ ? g_prev_ : g_next_;
        outside_ = to_outside_ ? next_ : prev_;
        g_out_ = to_outside_ ? g_next_ : g_prev_;
        if (g_in >= 0.0) {
            result_ = inside_; // folding landed exactly on tangency
            end_gap_ = g_in;
            phase_ = Phase::Done;
            return;
        }
        w_in_ = g_in;
        w_out_ = g_out_;
        side_ = 0;
        refinements_ = 0;
        phase_ = Phase::Refine;
        refineOrEnd();
    }
    void refineOrEnd() {
        if (!(refinements_ < kMaxBisections && g_out_ > tolerance_)) {
            result_ = outside_;
            end_gap_ = g_out_;
            phase_ = Phase::Done;
        }
    }

    const JointSearch* search_ = nullptr;
    double start_ = 0.0;
    double limit_ = 0.0;
    double tolerance_ = 0.0;
    double result_ = 0.0;
    double end_gap_ = 0.0;
    double prev_ = 0.0;
    double g_prev_ = 0.0;
    double next_ = 0.0;
    double g_next_ = 0.0;
    double best_ = 0.0;
    double best_gap_ = 0.0;
    double inside_ = 0.0;
    double outside_ = 0.0;
    double g_out_ = 0.0;
    double w_in_ = 0.0;
    double w_out_ = 0.0;
    int steps_ = 0;
    int refinements_ = 0;
    int side_ = 0;
    bool to_outside_ = false;
    bool found_ = false;
    Phase phase_ = Phase::Done;
};

} // namespace handd::model::joint_search
