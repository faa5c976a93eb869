// Convex primitives: exact signed distance, closest point, normal; ray exit of an inflated shape.
#include "model/shape.hpp"

#include <algorithm>
#include <cmath>

namespace handd::model {

namespace {

// Tie-breaking rules (deterministic, so replays are bit-identical):
// - inside (and exactly on the surface) the nearest face wins; on equal depth the box prefers
//   the z face over y over x, the cylinder prefers a cap over the side;
// - a point exactly midway between two opposite faces takes the positive one (+x, +y, +z);
// - the centre of a sphere, and a point on a cylinder's axis assigned to the side, take +z
//   and +x respectively.
// Points exactly on an edge, corner or rim therefore get one face's normal; just outside they
// get the direction from the closest point, which tends to the bisector along a diagonal.

double signOf(double v) {
    return v >= 0.0 ? 1.0 : -1.0;
}

SurfaceQuery querySphere(double r, const Vec3& p) {
    const double len = glm::length(p);
    // Centre: every direction is nearest; pick +z.
    const Vec3 n = len > 0.0 ? p / len : Vec3{0.0, 0.0, 1.0};
    return SurfaceQuery{len - r, r * n, n};
}

SurfaceQuery queryCylinder(double r, double hh, const Vec3& p) {
    const double rho = std::sqrt(p.x * p.x + p.y * p.y);
    const double dr = rho - r;            // > 0 outside the side
    const double dz = std::abs(p.z) - hh; // > 0 beyond a cap
    const double sz = signOf(p.z);
    // Outside: the closest point clamps the radius and the height; the normal lies in the
    // plane spanned by the radial direction and z, built from the two excesses (no cancellation).
    if (dr > 0.0 || dz > 0.0) {
        const double er = dr > 0.0 ? dr : 0.0;
        const double ez = dz > 0.0 ? dz : 0.0;
        const double dist = std::sqrt(er * er + ez * ez);
        const Vec3 radial = er > 0.0 ? Vec3{p.x / rho, p.y / rho, 0.0} : Vec3{0.0};
        const Vec3 n = (er * radial + Vec3{0.0, 0.0, ez * sz}) / dist;
        const Vec3 c{er > 0.0 ? r * radial.x : p.x, er > 0.0 ? r * radial.y : p.y,
                     ez > 0.0 ? sz * hh : p.z};
        return SurfaceQuery{dist, c, n};
    }
    // Inside or on the surface, a cap nearer (or as near): project onto it.
    if (dz >= dr) {
        return SurfaceQuery{dz, Vec3{p.x, p.y, sz * hh}, Vec3{0.0, 0.0, sz}};
    }
    // Inside, the side nearer: project radially (on the axis, towards +x).
    const Vec3 radial = rho > 0.0 ? Vec3{p.x / rho, p.y / rho, 0.0} : Vec3{1.0, 0.0, 0.0};
    return SurfaceQuery{dr, Vec3{r * radial.x, r * radial.y, p.z}, radial};
}

SurfaceQuery queryBox(const Vec3& h, const Vec3& p) {
    const Vec3 q = glm::abs(p) - h; // per-axis excess, > 0 outside that slab
    // Outside: clamp to the box (exact), normal from the closest point to p.
    if (q.x > 0.0 || q.y > 0.0 || q.z > 0.0) {
        const Vec3 c = glm::clamp(p, -h, h);
        const Vec3 d = p - c;
        const double dist = glm::length(d);
        return SurfaceQuery{dist, c, d / dist};
    }
    // Inside or on the surface: the face of largest excess.
    const int k = largestExcessAxis(q);
    const double s = signOf(p[k]);
    SurfaceQuery out{q[k], p, Vec3{0.0}};
    out.closest[k] = s * h[k];
    out.normal[k] = s;
    return out;
}

// Exit parameter of the ray o + t*d from the ball of radius R about the origin (o inside it).
// Larger root of |o + t d|^2 = R^2, in the form that avoids cancellation.
double ballExit(const Vec3& o, const Vec3& d, double R) {
    const double a = glm::dot(d, d);
    const double b = glm::dot(o, d);
    const double c = glm::dot(o, o) - R * R; // < 0 inside
    const double disc = std::sqrt(std::max(b * b - a * c, 0.0));
    const double t = b <= 0.0 ? (disc - b) / a : -c / (b + disc);
    return std::max(t, 0.0);
}

} // namespace

SurfaceQuery queryLocal(const Shape& shape, const Vec3& p) {
    switch (shape.kind) {
    case ShapeKind::Sphere:
        return querySphere(shape.radius, p);
    case ShapeKind::Cylinder:
        return queryCylinder(shape.radius, shape.half_height, p);
    case ShapeKind::Box:
        return queryBox(shape.half_extents, p);
    }
    return SurfaceQuery{};
}

// queryLocal()'s distance alone, by the same operations (so the same value, bit for bit),
// without the closest point and normal: the root finds ask for nothing else.
double signedDistanceLocal(const Shape& shape, const Vec3& p) {
    switch (shape.kind) {
    case ShapeKind::Sphere:
        return glm::length(p) - shape.radius;
    case ShapeKind::Cylinder: {
        const double rho = std::sqrt(p.x * p.x + p.y * p.y);
        const double dr = rho - shape.radius;
        const double dz = std::abs(p.z) - shape.half_height;
        if (dr > 0.0 || dz > 0.0) {
            const double er = dr > 0.0 ? dr : 0.0;
            const double ez = dz > 0.0 ? dz : 0.0;
            return std::sqrt(er * er + ez * ez);
        }
        return dz >= dr ? dz : dr;
    }
    case ShapeKind::Box: {
        const Vec3& h = shape.half_extents;
        const Vec3 q = glm::abs(p) - h;
        if (q.x > 0.0 || q.y > 0.0 || q.z > 0.0) {
            return glm::length(p - glm::clamp(p, -h, h));
        }
        return q[largestExcessAxis(q)];
    }
    }
    return 0.0;
}

// Radius of the smallest origin-centred sphere containing the shape.
double boundingRadius(const Shape& shape) {
    switch (shape.kind) {
    case ShapeKind::Sphere:
        return shape.radius;
    case ShapeKind::Cylinder:
        return std::sqrt(shape.radius * shape.radius + shape.half_height * shape.half_height);
    case ShapeKind::Box:
        return glm::length(shape.half_extents);
    }
    return 0.0;
}

// World query: into the object frame, query, closest point and normal back to world.
SurfaceQuery query(const Object& object, const Vec3& world_point) {
    return query(object, object.world_from_object.inverse(), world_point);
}

SurfaceQuery query(const Object& object, const Pose& object_from_world, const Vec3& world_point) {
    const Pose& pose = object.world_from_object;
    SurfaceQuery q = queryLocal(object.shape, object_from_world.apply(world_point));
    q.closest = pose.apply(q.closest);
    q.normal = pose.rotate(q.normal);
    return q;
}

double signedDistance(const Object& object, const Vec3& world_point) {
    return signedDistanceLocal(object.shape, object.world_from_object.inverse().apply(world_point));
}

double signedDistance(const Object& object, const Pose& object_from_world,
                      const Vec3& world_point) {
    return signedDistanceLocal(object.shape, object_from_world.apply(world_point));
}

// Ray exit: the set {phi < clearance} is convex, so g(t) = phi(o + t d) - clearance is convex
// along the ray and, negative at 0, crosses zero once. Exact for the sphere; otherwise bisection
// on a bracket whose far end is outside the inflated bounding sphere. Returns the upper end, so
// the returned point always satisfies phi >= clearance (up to rounding). A zero dir returns 0.
double rayExit(const Object& object, const Vec3& origin, const Vec3& dir, double clearance) {
    const Pose from_world = object.world_from_object.inverse();
    const Vec3 o = from_world.apply(origin);
    const Vec3 d = from_world.rotate(dir);
    const Shape& shape = object.shape;
    const double len = glm::length(d);
    if (len == 0.0 || signedDistanceLocal(shape, o) >= clearance) {
        return 0.0;
    }
    if (shape.kind == ShapeKind::Sphere) {
        return ballExit(o, d, shape.radius + clearance);
    }

    // Bracket: at distance boundingRadius + max(clearance, 0) + margin from the centre, phi is
    // at least clearance (triangle inequality), and t_hi reaches that distance along the ray.
    constexpr double kMargin = 1e-6;
    constexpr double kTolerance = 1e-9;
    constexpr int kMaxIterations = 64;
    double lo = 0.0;
    double hi = (glm::length(o) + boundingRadius(shape) + std::max(clearance, 0.0) + kMargin) / len;
    // Bisection, bounded: about 28 halvings for a 0.2 m bracket.
    for (int i = 0; i < kMaxIterations && hi - lo > kTolerance; ++i) {
        const double mid = 0.5 * (lo + hi);
        if (signedDistanceLocal(shape, o + mid * d) >= clearance) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    return hi;
}

int deepestPenetrated(std::span<const Object> objects, const Vec3& centre, double radius,
                      double& distance, std::span<const double> bounds) {
    return deepestPenetratedIn(SceneView{objects, bounds, {}, false}, centre, radius, distance);
}

int deepestPenetratedIn(const SceneView& scene, const Vec3& centre, double radius,
                        double& distance) {
    return deepestPenetratedExcept(scene, centre, radius, distance,
                                   [](const Object&) { return false; });
}

} // namespace handd::model
