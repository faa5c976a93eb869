// A large scene for the daemon under load, written as a scene file (TOML).
#include "tests/bench/load/scene.hpp"

#include <fstream>
#include <stdexcept>

#include "daemon/sim/scenario.hpp"
#include "tests/unit/harness/scene_toml.hpp"

namespace handd::load {

void writeLargeScene(const std::string& path, const std::string& scenario, int objects) {
    const auto s = sim::makeScenario(scenario);
    if (!s)
        throw std::runtime_error("no scenario " + scenario);
    std::vector<model::Object> scene = s->scene();
    std::ofstream out(path);
    int max_id = 0;
    for (const auto& o : scene) {
        testing::writeSceneObject(out, o);
        max_id = std::max(max_id, o.id);
    }
    for (int i = static_cast<int>(scene.size()); i < objects; ++i) {
        model::Object o;
        o.id = max_id + 1 + i;
        o.shape.kind = model::ShapeKind::Sphere;
        o.shape.radius = 0.02;
        o.world_from_object.position =
            model::Vec3(3.0 + 0.1 * (i % 100), 0.1 * ((i / 100) % 100), 0.1 * (i / 10000));
        testing::writeSceneObject(out, o);
    }
    out.close();
    if (!out)
        throw std::runtime_error("cannot write " + path);
}

} // namespace handd::load
