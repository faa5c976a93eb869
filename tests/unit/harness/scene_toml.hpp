// An object as a scene file (TOML) spells it, every digit kept: the tests' and load tool's scenes.
#pragma once

#include <cstdio>
#include <ostream>
#include <string>

#include "model/shape.hpp"

namespace handd::testing {

// %.17g: the daemon reads back the very doubles written.
inline std::string sceneNumber(double v) {
    char buf[40];
    std::snprintf(buf, sizeof(buf), "%.17g", v);
    return buf;
}

inline void writeSceneObject(std::ostream& out, const model::Object& o) {
    const auto n = sceneNumber;
    const auto& p = o.world_from_object.position;
    const auto& q = o.world_from_object.orientation;
    out << "[[object]]\nid = " << o.id << "\n";
    switch (o.shape.kind) {
    case model::ShapeKind::Sphere:
        out << "shape = \"sphere\"\nradius = " << n(o.shape.radius) << "\n";
        break;
    case model::ShapeKind::Cylinder:
        out << "shape = \"cylinder\"\nradius = " << n(o.shape.radius)
            << "\nhalf_height = " << n(o.shape.half_height) << "\n";
        break;
    case model::ShapeKind::Box:
        out << "shape = \"box\"\nhalf_extents = [" << n(o.shape.half_extents.x) << ", "
            << n(o.shape.half_extents.y) << ", " << n(o.shape.half_extents.z) << "]\n";
        break;
    }
    out << "position = [" << n(p.x) << ", " << n(p.y) << ", " << n(p.z) << "]\norientation = ["
        << n(q.w) << ", " << n(q.x) << ", " << n(q.y) << ", " << n(q.z)
        << "]\nmu_max = " << n(o.mu_max) << "\n";
}

} // namespace handd::testing
