// Unit tests of the closed-form root finds on a circle: against a dense scan of the exact distance.
// links:
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "model/circle_roots.hpp"

using namespace handd::model;
using namespace handd::model::circle_roots;

namespace {

constexpr double kClearance = 5e-6;

Vec3 at(const Arc& arc, double s) {
    return arc.centre + std::cos(s) * arc.u + std::sin(s) * arc.w;
}

double gap(const Shape& shape, double r, const Arc& arc, double s) {
    return signedDistanceLocal(shape, at(arc, s)) - r;
}

// The scan: the first sample at or past which `want` holds, then bisection between it and the
// sample before, so the crossing is exact to rounding. -1 when no sample holds it.
template <typename Want>
double firstWhere(const Shape& shape, double r, const Arc& arc, Want want, int samples = 20000) {
    double prev = 0.0;
    for (int i = 1; i <= samples; ++i) {
        const double s = arc.span * i / samples;
        if (want(gap(shape, r, arc, s))) {
            double lo = prev, hi = s;
            for (int k = 0; k < 80; ++k) {
                const double mid = 0.5 * (lo + hi);
                (want(gap(shape, r, arc, mid)) ? hi : lo) = mid;
            }
            return hi;
        }
        prev = s;
    }
    return -1.0;
}

struct Random {
    std::mt19937_64 rng{20261224};
    double uniform(double lo, double hi) { return std::uniform_real_distribution<>(lo, hi)(rng); }
    Vec3 vec(double lo, double hi) {
        return Vec3{uniform(lo, hi), uniform(lo, hi), uniform(lo, hi)};
    }
    // A circle of radius `arm` through (about) `near`, in a random plane.
    Arc arc(const Vec3& near) {
        Vec3 a = glm::normalize(vec(-1.0, 1.0));
        Vec3 b = glm::normalize(glm::cross(a, vec(-1.0, 1.0)));
        const double arm = uniform(0.02, 0.06);
        Arc out;
        out.u = arm * a;
        out.w = arm * b;
        out.centre = near - out.u;
        out.arm = arm;
        out.span = uniform(0.05, 6.28);
        return out;
    }
    // A random sensor of radius r on a random arc through (about) a point within `spread` of
    // a random shape's centre, and its gap at the start.
    struct Case {
        Shape shape;
        double r = 0.0;
        Arc arc;
        double g0 = 0.0;
    };
    Case next(double spread) {
        Case c;
        c.shape = shape();
        c.r = uniform(0.005, 0.01);
        c.arc = arc(vec(-spread, spread));
        c.g0 = gap(c.shape, c.r, c.arc, 0.0);
        return c;
    }
    Shape shape() {
        Shape s;
        if (uniform(0.0, 1.0) < 0.5) {
            s.kind = ShapeKind::Sphere;
            s.radius = uniform(0.01, 0.1);
        } else {
            s.kind = ShapeKind::Box;
            s.half_extents = vec(0.005, 0.2);
        }
        return s;
    }
};

} // namespace

// Unfolding out of a sphere or a box: where the answer is known it is the first turn at which
// the gap reaches the clearance, having crossed tangency; without a tangency within the span, a
// turn no more penetrating than any scanned.
TEST(CircleRoots, LeaveIsTheFirstTurnAtTheClearanceOrTheLeastPenetrating) {
    Random rnd;
    int known = 0, reached = 0, tried = 0;
    for (int n = 0; n < 2000; ++n) {
        const auto [shape, r, arc, g0] = rnd.next(0.05);
        if (!(g0 < 0.0)) {
            continue;
        }
        ++tried;
        const Answer a = leave(shape, r, arc, kClearance, g0);
        if (a.outcome == Outcome::Unknown) {
            continue;
        }
        ++known;
        const double tangent = firstWhere(shape, r, arc, [](double g) { return g >= 0.0; });
        ASSERT_GE(a.s, 0.0);
        ASSERT_LE(a.s, arc.span);
        if (a.outcome == Outcome::Reached) {
            ++reached;
            ASSERT_GE(tangent, 0.0) << n;
            const double clear =
                firstWhere(shape, r, arc, [](double g) { return g >= kClearance; });
            EXPECT_NEAR(a.s, clear, 1e-7) << n;
            EXPECT_NEAR(gap(shape, r, arc, a.s), kClearance, 1e-10) << n;
            EXPECT_LE(tangent, a.s + 1e-12) << n;
        } else {
            EXPECT_LT(tangent, 0.0) << "a tangency the closed form missed, case " << n;
            double best = gap(shape, r, arc, 0.0);
            for (int i = 1; i <= 4000; ++i) {
                best = std::max(best, gap(shape, r, arc, arc.span * i / 4000));
            }
            EXPECT_GE(gap(shape, r, arc, a.s), best - 1e-12) << n;
        }
    }
    // Most cases are the closed form's (the rest: arcs that may leave a box's prism).
    EXPECT_GT(tried, 600);
    EXPECT_GT(known, tried / 2);
    EXPECT_GT(reached, known / 4);
}

// Folding onto a sphere or a box: the last turn at the clearance before the first tangency (or
// the start, when within the clearance all the way), and no tangency when it says so.
TEST(CircleRoots, MeetIsTheLastTurnAtTheClearanceBeforeTangency) {
    Random rnd;
    int known = 0, reached = 0, stayed = 0, tried = 0;
    for (int n = 0; n < 2500; ++n) {
        const auto [shape, r, arc, g0] = rnd.next(0.12);
        if (!(g0 > 0.0)) {
            continue;
        }
        ++tried;
        const Answer a = meet(shape, r, arc, kClearance, g0);
        if (a.outcome == Outcome::Unknown) {
            continue;
        }
        ++known;
        const double tangent = firstWhere(shape, r, arc, [](double g) { return g <= 0.0; });
        if (a.outcome == Outcome::NotReached) {
            EXPECT_LT(tangent, 0.0) << "a tangency the closed form missed, case " << n;
            EXPECT_EQ(a.s, 0.0);
            continue;
        }
        ++reached;
        ASSERT_GE(tangent, 0.0) << n;
        EXPECT_LT(a.s, tangent) << n;
        if (a.s == 0.0) {
            ++stayed;
            EXPECT_LE(g0, kClearance + 1e-12) << n;
        } else {
            EXPECT_NEAR(gap(shape, r, arc, a.s), kClearance, 1e-10) << n;
        }
        // Past the answer, up to tangency, the gap stays within the clearance.
        for (int i = 1; i < 200; ++i) {
            const double s = a.s + (tangent - a.s) * i / 200;
            EXPECT_LE(gap(shape, r, arc, s), kClearance + 1e-10) << n;
        }
    }
    EXPECT_GT(tried, 600);
    EXPECT_GT(known, tried / 2);
    EXPECT_GT(reached, known / 10);
}

// A start within the clearance, folding straight on: the joint stays where it is.
TEST(CircleRoots, AFoldFromWithinTheClearanceStays) {
    Shape box;
    box.kind = ShapeKind::Box;
    box.half_extents = Vec3{0.1, 0.1, 0.01};
    const double r = 0.008;
    // On a circle of radius 0.04 about x, 3 um above tangency, moving down at s = 0.
    Arc arc;
    arc.arm = 0.04;
    arc.u = Vec3{0.0, 0.04, 0.0};
    arc.w = Vec3{0.0, 0.0, -0.04};
    arc.centre = Vec3{0.0, 0.0, 0.018 + 3e-6} - arc.u;
    arc.span = 1.0;
    const Answer a = meet(box, r, arc, kClearance, gap(box, r, arc, 0.0));
    EXPECT_EQ(a.outcome, Outcome::Reached);
    EXPECT_EQ(a.s, 0.0);
}

// What the closed form leaves to the sweep: a cylinder, a start within rounding of tangency, an
// arc that may leave a box's prism, a box's edge region.
TEST(CircleRoots, SaysUnknownWhereItCannotBeSure) {
    const double r = 0.008;
    Arc arc;
    arc.arm = 0.04;
    arc.u = Vec3{0.04, 0.0, 0.0};
    arc.w = Vec3{0.0, 0.0, 0.04};
    arc.centre = Vec3{0.0, 0.0, 0.0};
    arc.span = 1.0;
    Shape cylinder;
    cylinder.kind = ShapeKind::Cylinder;
    EXPECT_EQ(leave(cylinder, r, arc, kClearance, -0.01).outcome, Outcome::Unknown);
    Shape sphere;
    sphere.kind = ShapeKind::Sphere;
    sphere.radius = 0.032;
    EXPECT_EQ(leave(sphere, r, arc, kClearance, -1e-13).outcome, Outcome::Unknown);
    EXPECT_EQ(meet(sphere, r, arc, kClearance, 1e-13).outcome, Outcome::Unknown);
    // A small box the sensor's arc sweeps far past the sides of.
    Shape box;
    box.kind = ShapeKind::Box;
    box.half_extents = Vec3{0.01, 0.01, 0.05};
    arc.centre = Vec3{0.0, 0.0, 0.0} - arc.u;
    EXPECT_EQ(leave(box, r, arc, kClearance, gap(box, r, arc, 0.0)).outcome, Outcome::Unknown);
    // Beyond an edge (two excesses): no face's prism.
    arc.centre = Vec3{0.02, 0.0, 0.06} - arc.u;
    EXPECT_EQ(meet(box, r, arc, kClearance, gap(box, r, arc, 0.0)).outcome, Outcome::Unknown);
}

// firstAfterZero()'s shortcuts within a turn of 0 give the bits of the plain reduction.
TEST(CircleRoots, TurnReductionIsThePlainOneBitwise) {
    const auto plain = [](double x) {
        const double s = x - detail::kTwoPi * std::floor(x / detail::kTwoPi);
        return s > 0.0 ? s : detail::kTwoPi;
    };
    const auto same = [](double a, double b) {
        return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
    };
    std::vector<double> xs{0.0,
                           -0.0,
                           1e-300,
                           -1e-300,
                           detail::kTwoPi,
                           -detail::kTwoPi,
                           detail::kPi,
                           -detail::kPi,
                           0.999 * detail::kTwoPi,
                           -0.999 * detail::kTwoPi,
                           3.0 * detail::kTwoPi,
                           -5.5};
    for (double x : std::vector<double>(xs)) {
        xs.push_back(std::nextafter(x, 1e9));
        xs.push_back(std::nextafter(x, -1e9));
    }
    std::mt19937 rng(23u);
    std::uniform_real_distribution<double> wide(-20.0, 20.0);
    for (int i = 0; i < 200000; ++i) {
        xs.push_back(wide(rng));
    }
    for (double x : xs) {
        ASSERT_TRUE(same(detail::firstAfterZero(x), plain(x))) << x;
    }
}
