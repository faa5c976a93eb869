// Convex primitives (sphere, cylinder, box): exact distance, closest point, normal, ray exit.
#pragma once

#include <span>

#include "model/params.hpp"
#include "model/types.hpp"

namespace handd::model {

enum class ShapeKind : std::uint8_t { Sphere, Cylinder, Box };

// Local frame: centred at the origin; a cylinder's axis is local z.
struct Shape {
    ShapeKind kind = ShapeKind::Sphere;
    double radius = 0.05;      // sphere, cylinder
    double half_height = 0.05; // cylinder
    Vec3 half_extents{0.05};   // box
};

// Answer of a point query against a primitive.
// distance: signed (negative inside); closest: nearest surface point; normal: outward unit
// normal (outside: direction from closest to the point; inside: normal of the nearest face).
struct SurfaceQuery {
    double distance = 0.0;
    Vec3 closest{0.0};
    Vec3 normal{0.0, 0.0, 1.0};
};

// The axis of a box's largest excess q = |p| - h: from inside, its nearest face's (ties: z,
// then y, then x, so that replays are bit-identical).
inline int largestExcessAxis(const Vec3& q) {
    int k = 2;
    if (q.y > q[k]) {
        k = 1;
    }
    if (q.x > q[k]) {
        k = 0;
    }
    return k;
}

SurfaceQuery queryLocal(const Shape& shape, const Vec3& p);
double signedDistanceLocal(const Shape& shape, const Vec3& p);
double boundingRadius(const Shape& shape);

// A scene object: a shape placed in the world, with its static friction coefficient.
struct Object {
    int id = 0;
    Shape shape;
    Pose world_from_object;
    double mu_max = kDefaultMuMax;
};

SurfaceQuery query(const Object& object, const Vec3& world_point);
double signedDistance(const Object& object, const Vec3& world_point);
// The same, with `object_from_world` = world_from_object.inverse() taken by the caller once for
// many queries: the same values, bit for bit.
SurfaceQuery query(const Object& object, const Pose& object_from_world, const Vec3& world_point);
double signedDistance(const Object& object, const Pose& object_from_world, const Vec3& world_point);

// The inverse pose of the object last asked for, kept: a loop that queries one object from
// many sensors (the automaton's distances, the posture pass's object sets) takes it once.
// Only while no object moves.
class InverseMemo {
public:
    const Pose& of(const Object& object) {
        if (&object != object_) {
            inverse_ = object.world_from_object.inverse();
            object_ = &object;
        }
        return inverse_;
    }

private:
    const Object* object_ = nullptr;
    Pose inverse_;
};

// What a query over the scene visits: every object, or (culled) only `candidates`, indices
// in increasing order from the broad phase, which leaves out only objects every bounding-sphere
// cull would reject, so that a query gives the same answer either way. `bounds`, when given,
// holds boundingRadius() of each object.
struct SceneView {
    std::span<const Object> objects;
    std::span<const double> bounds;
    std::span<const int> candidates;
    bool culled = false;
};

// Calls visit(i) for the objects `scene` visits, in increasing index order.
template <typename Visit> void forEachObject(const SceneView& scene, Visit&& visit) {
    if (scene.culled) {
        for (const int i : scene.candidates) {
            visit(static_cast<std::size_t>(i));
        }
    } else {
        for (std::size_t i = 0; i < scene.objects.size(); ++i) {
            visit(i);
        }
    }
}

// The object a sphere at `centre` with `radius` penetrates deepest (signed distance below
// radius, the smallest wins), or -1; `distance` gets that signed distance (radius if none).
// Bounding spheres cull first, which matters with a hundred objects; `bounds`, when given,
// holds boundingRadius() of each object so the cull needs no square root.
int deepestPenetrated(std::span<const Object> objects, const Vec3& centre, double radius,
                      double& distance, std::span<const double> bounds = {});
int deepestPenetratedIn(const SceneView& scene, const Vec3& centre, double radius,
                        double& distance);
// The same, leaving out the objects `skip(object)` names (the caller knows the sphere clear of
// them, so none of them could be the answer): the same answer without their distances.
template <typename Skip>
int deepestPenetratedExcept(const SceneView& scene, const Vec3& centre, double radius,
                            double& distance, Skip&& skip) {
    int best = -1;
    distance = radius;
    forEachObject(scene, [&](std::size_t i) {
        const Object& object = scene.objects[i];
        const double reach =
            (scene.bounds.empty() ? boundingRadius(object.shape) : scene.bounds[i]) + radius;
        const Vec3 offset = centre - object.world_from_object.position;
        if (glm::dot(offset, offset) >= reach * reach || skip(object)) {
            return;
        }
        const double d = signedDistance(object, centre);
        if (d < distance) {
            distance = d;
            best = static_cast<int>(i);
        }
    });
    return best;
}

// Smallest t >= 0 with signedDistance(origin + t*dir) >= clearance (dir a unit vector).
// Exact up to 1e-9 m: the inflated convex set is convex, so the ray leaves it once.
double rayExit(const Object& object, const Vec3& origin, const Vec3& dir, double clearance);

} // namespace handd::model
