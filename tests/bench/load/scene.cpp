// A large scene for the daemon under load, written as a scene file (TOML).
#include "tests/bench/load/scene.hpp"

#include <cstdio>
#include <fstream>
#include <stdexcept>

#include "daemon/sim/scenario.hpp"

namespace handd::load {

namespace {

// Every digit: the daemon reads back the very doubles the scenario placed.
std::string number(double v) {
    char buf[40];
    std::snprintf(buf, sizeof(buf), "%.17g", v);
    return buf;
}

void writeObject(std::ofstream& out, const model::Object& o) {
    const auto& p = o.world_from_object.position;
    const auto& q = o.world_from_object.orientation;
    out << "[[object]]\nid = " << o.id << "\n";
    switch (o.shape.kind) {
    case model::ShapeKind::Sphere:
        out << "shape = \"sphere\"\nradius = " << number(o.shape.radius) << "\n";
        break;
    case model::ShapeKind::Cylinder:
        out << "shape = \"cylinder\"\nradius = " << number(o.shape.radius)
            << "\nhalf_height = " << number(o.shape.half_height) << "\n";
        break;
    case model::ShapeKind::Box:
        out << "shape = \"box\"\nhalf_extents = [" << number(o.shape.half_extents.x) << ", "
            << number(o.shape.half_extents.y) << ", " << number(o.shape.half_extents.z) << "]\n";
        break;
    }
    out << "position = [" << number(p.x) << ", " << number(p.y) << ", " << number(p.z)
        << "]\norientation = [" << number(q.w) << ", " << number(q.x) << ", " << number(q.y) << ", "
        << number(q.z) << "]\nmu_max = " << number(o.mu_max) << "\n";
}

} // namespace

void writeLargeScene(const std::string& path, const std::string& scenario, int objects) {
    const auto s = sim::makeScenario(scenario);
    if (!s)
        throw std::runtime_error("no scenario " + scenario);
    std::vector<model::Object> scene = s->scene();
    std::ofstream out(path);
    int max_id = 0;
    for (const auto& o : scene) {
        writeObject(out, o);
        max_id = std::max(max_id, o.id);
    }
    for (int i = static_cast<int>(scene.size()); i < objects; ++i) {
        model::Object o;
        o.id = max_id + 1 + i;
        o.shape.kind = model::ShapeKind::Sphere;
        o.shape.radius = 0.02;
        o.world_from_object.position =
            model::Vec3(3.0 + 0.1 * (i % 100), 0.1 * ((i / 100) % 100), 0.1 * (i / 10000));
        writeObject(out, o);
    }
    out.close();
    if (!out)
        throw std::runtime_error("cannot write " + path);
}

} // namespace handd::load
