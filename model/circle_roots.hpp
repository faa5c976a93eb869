// Closed-form root finds: where a sensor on a circle first clears or meets a sphere or a box.
// A root find on one joint moves the sensor on a circle. Against a sphere the squared distance
// along it, and against a box within the prism over one pair of faces the distance, is a
// sinusoid of the turn, a + rho cos(s - psi): its crossings of a level are an atan2 and an acos
// away, where a sweep and its refinement take a chain of three to five evaluations, each
// waiting on the one before. Where the closed form cannot be sure (a cylinder, several
// objects, an arc that may leave the prism, a start within rounding of a level) it says so,
// and the caller sweeps (joint_search.hpp). docs/model-hand.md, "Root finds".
#pragma once

#include <algorithm>
#include <cmath>

#include "model/shape.hpp"

namespace handd::model::circle_roots {

// The sensor at p(s) = centre + cos(s) u + sin(s) w, in the object's frame, for turns s in
// [0, span] along the search's direction; u and w orthogonal, both of length `arm` (the
// sensor's distance from the joint axis).
struct Arc {
    Vec3 centre;
    Vec3 u;
    Vec3 w;
    double arm = 0.0;
    double span = 0.0;
};

enum class Outcome : unsigned char {
    Unknown,   // the closed form cannot say: sweep
    Reached,   // at turn s
    NotReached // within span: s is where the search ends (leave: least penetrating; meet: 0)
};

struct Answer {
    Outcome outcome = Outcome::Unknown;
    double s = 0.0;
};

namespace detail {

constexpr double kTwoPi = 6.283185307179586;
constexpr double kPi = 3.141592653589793;
// A gap within this of a level at the start is left to the sweep: the circle's arithmetic and
// the frames' may disagree on its side by some 1e-17 m.
constexpr double kHair = 1e-12; // m
// A crossing closer than this to the start could be rounding's (acos is ill-conditioned at
// a crest): the sweep decides.
constexpr double kLeast = 1e-9; // rad

// The smallest s > 0 with s = x (mod 2 pi). Most x are within a turn of 0, where the floor is
// known without the division (0 or -1: the same arithmetic after it, so the same bits); a
// margin keeps the quotient far from an integer there.
inline double firstAfterZero(double x) {
    constexpr double kSure = 0.999 * kTwoPi;
    double s = 0.0;
    if (x > 0.0 && x < kSure) {
        s = x; // x - kTwoPi * 0.0
    } else if (x > -kSure && x <= 0.0) {
        s = x + kTwoPi; // x - kTwoPi * -1.0
    } else {
        s = x - kTwoPi * std::floor(x / kTwoPi);
    }
    return s > 0.0 ? s : kTwoPi;
}

// F(s) = a + rho cos(s - psi) = a + U cos(s) + W sin(s), rho > 0.
struct Sinusoid {
    double a = 0.0;
    double rho = 0.0;
    double psi = 0.0;

    static Sinusoid of(double a, double U, double W) {
        return Sinusoid{a, std::sqrt(U * U + W * W), std::atan2(W, U)};
    }
    Sinusoid negated() const { return Sinusoid{-a, rho, psi + kPi}; }
    // Half the width of F's excursion above `level`: F = level at psi +- halfWidth; < 0 when
    // F never reaches the level (or is above it all the way round).
    double halfWidth(double level) const {
        const double k = (level - a) / rho;
        return k >= -1.0 && k <= 1.0 ? std::acos(k) : -1.0;
    }
    double at(double s) const { return a + rho * std::cos(s - psi); }
    // Where F is largest over [0, span].
    double argmax(double span) const {
        const double crest = firstAfterZero(psi);
        if (crest <= span) {
            return crest;
        }
        return at(span) > at(0.0) ? span : 0.0;
    }
};

// How far a coordinate can get from the box's centre over [0, span]: c + cos(s) u + sin(s) w
// is c + u + s w (its tangent at 0) within arm s^2 / 2 (its second derivative is at most
// hypot(u, w) <= arm), and the tangent is largest at an end.
inline double reachOver(double c, double u, double w, double arm, double span) {
    return std::max(std::abs(c + u), std::abs(c + u + span * w)) + 0.5 * arm * span * span;
}

// Does the arc over [0, span] stay where the box's faces off `axis` are farther than `margin`
// in, i.e. |p_j| <= h_j - margin for both j != axis?
inline bool staysWithin(const Vec3& h, const Arc& arc, int axis, double span, double margin) {
    for (int j = 0; j < 3; ++j) {
        if (j != axis &&
            !(reachOver(arc.centre[j], arc.u[j], arc.w[j], arc.arm, span) <= h[j] - margin)) {
            return false;
        }
    }
    return true;
}

// The face pair a start's nearest feature lies across: inside, the face of largest excess
// (as queryLocal()); outside, the one axis with an excess (-1 at an edge or a corner).
inline int faceAxis(const Vec3& h, const Vec3& p, bool inside) {
    const Vec3 q = glm::abs(p) - h;
    if (inside) {
        return largestExcessAxis(q);
    }
    if ((q.x > 0.0) + (q.y > 0.0) + (q.z > 0.0) != 1) {
        return -1;
    }
    return q.x > 0.0 ? 0 : q.y > 0.0 ? 1 : 2;
}

// The sensor's level functions along the arc: for a sphere F = |p|^2 against (R + r + x)^2,
// for a box's face F = +-p_k against h_k + r + x.
struct Levels {
    Sinusoid f;
    double tangent = 0.0; // F at tangency
    double clear = 0.0;   // F at the clearance
};

inline Levels sphereLevels(double R, double r, const Arc& arc, double clearance) {
    // |p|^2 = |c|^2 + (|u|^2 + |w|^2) / 2 + 2 c.u cos(s) + 2 c.w sin(s): u and w orthogonal,
    // of one length, up to rounding (a part in 1e16 of arm^2).
    const double a =
        glm::dot(arc.centre, arc.centre) + 0.5 * (glm::dot(arc.u, arc.u) + glm::dot(arc.w, arc.w));
    return Levels{
        Sinusoid::of(a, 2.0 * glm::dot(arc.centre, arc.u), 2.0 * glm::dot(arc.centre, arc.w)),
        (R + r) * (R + r), (R + r + clearance) * (R + r + clearance)};
}

inline Levels faceLevels(const Vec3& h, double r, const Arc& arc, int axis, double side,
                         double clearance) {
    return Levels{Sinusoid::of(side * arc.centre[axis], side * arc.u[axis], side * arc.w[axis]),
                  h[axis] + r, h[axis] + r + clearance};
}

} // namespace detail

// Unfolding: the sensor of radius r starts inside (g_start < 0, its gap at s = 0). Reached: the
// first turn at which its gap is `clearance`, after the first crossing of tangency and before
// the gap turns back. NotReached: no tangency within span; s is the least penetrating turn.
inline Answer leave(const Shape& shape, double r, const Arc& arc, double clearance,
                    double g_start) {
    using namespace detail;
    if (!(g_start < -kHair) || !(r > 0.0) || !(arc.arm > 0.0) || !(clearance > 0.0)) {
        return {};
    }
    Levels near;
    Levels far; // a box's opposite face (rho 0: none)
    int axis = -1;
    if (shape.kind == ShapeKind::Sphere) {
        near = sphereLevels(shape.radius, r, arc, clearance);
    } else if (shape.kind == ShapeKind::Box) {
        const Vec3& h = shape.half_extents;
        axis = faceAxis(h, arc.centre + arc.u, true);
        // No turn short of (clearance - g_start) / arm reaches the clearance: an arc that
        // leaves the prism before that leaves it before any answer (the trigonometry unspent).
        if (!staysWithin(h, arc, axis, (clearance - g_start) / arc.arm, 0.0)) {
            return {};
        }
        const double side = arc.centre[axis] + arc.u[axis] >= 0.0 ? 1.0 : -1.0;
        near = faceLevels(h, r, arc, axis, side, clearance);
        far = near;
        far.f = near.f.negated();
    } else {
        return {};
    }
    if (!(near.f.rho > 0.0)) {
        return {};
    }
    // F rises through a level at psi - halfWidth(level).
    const double alpha = near.f.halfWidth(near.tangent);
    double s_tangent = alpha >= 0.0 ? firstAfterZero(near.f.psi - alpha) : kTwoPi * 2.0;
    const double far_alpha = axis >= 0 ? far.f.halfWidth(far.tangent) : -1.0;
    const double s_far = far_alpha >= 0.0 ? firstAfterZero(far.f.psi - far_alpha) : kTwoPi * 2.0;
    const bool through_far = s_far < s_tangent;
    const Levels& exit = through_far ? far : near;
    const double exit_alpha = through_far ? far_alpha : alpha;
    s_tangent = std::min(s_tangent, s_far);
    if (s_tangent > arc.span) {
        // Never clear: the least penetrating turn, where the gap is a function of F alone (a
        // sphere; a box whose faces on `axis` stay the nearest all the way).
        if (axis < 0) {
            return Answer{Outcome::NotReached, near.f.argmax(arc.span)};
        }
        const Vec3& h = shape.half_extents;
        if (!staysWithin(h, arc, axis, arc.span, h[axis])) {
            return {};
        }
        const double s_near = near.f.argmax(arc.span);
        const double s_opposite = far.f.argmax(arc.span);
        return Answer{Outcome::NotReached,
                      near.f.at(s_near) >= far.f.at(s_opposite) ? s_near : s_opposite};
    }
    const double beta = exit.f.halfWidth(exit.clear);
    if (!(s_tangent >= kLeast) || beta < 0.0) {
        return {}; // a crossing at the start, or a graze that never reaches the clearance
    }
    // Between the two rising crossings F only rises: out through tangency, on to the clearance.
    const double s_clear = s_tangent + (exit_alpha - beta);
    if (!(s_clear <= arc.span)) {
        return {};
    }
    if (axis >= 0 && !staysWithin(shape.half_extents, arc, axis, s_clear, 0.0)) {
        return {};
    }
    return Answer{Outcome::Reached, s_clear};
}

// Folding: the sensor starts clear (g_start > 0). Reached: the last turn before the first
// tangency at which its gap is `clearance`, or 0 when it is within the clearance all the way
// there. NotReached: no tangency within span (s 0).
inline Answer meet(const Shape& shape, double r, const Arc& arc, double clearance, double g_start) {
    using namespace detail;
    if (!(g_start > kHair) || !(r > 0.0) || !(arc.arm > 0.0) || !(clearance > 0.0)) {
        return {};
    }
    Levels levels;
    int axis = -1;
    if (shape.kind == ShapeKind::Sphere) {
        levels = sphereLevels(shape.radius, r, arc, clearance);
    } else if (shape.kind == ShapeKind::Box) {
        const Vec3& h = shape.half_extents;
        const Vec3 p0 = arc.centre + arc.u;
        axis = faceAxis(h, p0, false);
        // Tangency is at least g_start / arm away (see leave()).
        if (axis < 0 || !staysWithin(h, arc, axis, g_start / arc.arm, 0.0)) {
            return {};
        }
        levels = faceLevels(h, r, arc, axis, p0[axis] >= 0.0 ? 1.0 : -1.0, clearance);
    } else {
        return {};
    }
    const detail::Sinusoid& f = levels.f;
    if (!(f.rho > 0.0)) {
        return {};
    }
    // F falls through a level at psi + halfWidth(level).
    const double alpha = f.halfWidth(levels.tangent);
    const double s_tangent = alpha >= 0.0 ? firstAfterZero(f.psi + alpha) : kTwoPi * 2.0;
    const double reach = std::min(s_tangent, arc.span);
    if (axis >= 0 && !staysWithin(shape.half_extents, arc, axis, reach, 0.0)) {
        return {};
    }
    if (s_tangent > arc.span) {
        return Answer{Outcome::NotReached, 0.0};
    }
    if (!(s_tangent >= kLeast)) {
        return {};
    }
    const double beta = f.halfWidth(levels.clear);
    const double s_clear = beta >= 0.0 ? firstAfterZero(f.psi + beta) : kTwoPi * 2.0;
    if (g_start > clearance + kHair) {
        // F falls through the clearance first, then through tangency, in one falling half.
        if (!(s_clear < s_tangent && s_clear >= kLeast)) {
            return {};
        }
        return Answer{Outcome::Reached, s_clear};
    }
    // Within the clearance at the start (or within a hair of it): stay, unless F first climbs
    // past the clearance and falls back through it before tangency.
    return Answer{Outcome::Reached, s_clear < s_tangent && s_clear >= kLeast ? s_clear : 0.0};
}

} // namespace handd::model::circle_roots
