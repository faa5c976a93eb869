// The objects' spatial hash visits every object a sphere may meet, once, as objects move.
// links:
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "model/object_grid.hpp"

namespace handd::model {
namespace {

struct Scene {
    std::vector<Object> objects;
    std::vector<double> bounds;
};

// Mostly small objects over a few metres, some larger than a cell, one 127 m away.
Scene randomScene(std::mt19937& rng, int n) {
    std::uniform_real_distribution<double> pos(-1.5, 1.5);
    std::uniform_real_distribution<double> size(0.002, 0.03);
    Scene s;
    for (int i = 0; i < n; ++i) {
        Object o;
        o.id = i;
        o.shape.kind = ShapeKind::Sphere;
        o.shape.radius = i % 50 == 7 ? 0.3 : size(rng); // some 2 % over a cell
        o.world_from_object.position = Vec3(pos(rng), pos(rng), 0.2 * pos(rng));
        if (i == 3) {
            o.world_from_object.position = Vec3(90.0, -90.0, 0.0);
        }
        s.objects.push_back(o);
        s.bounds.push_back(boundingRadius(o.shape));
    }
    return s;
}

// Every object whose bounding sphere meets the query's is visited, none twice.
void expectCovers(const ObjectGrid& grid, const Scene& s, const Vec3& centre, double radius) {
    std::vector<int> seen(s.objects.size(), 0);
    grid.visit(centre, radius, [&](int o) { ++seen[static_cast<std::size_t>(o)]; });
    int met = 0;
    for (std::size_t o = 0; o < s.objects.size(); ++o) {
        ASSERT_LE(seen[o], 1) << "object " << o << " visited twice";
        const Vec3& p = s.objects[o].world_from_object.position;
        const bool meets = !(glm::length(p - centre) >= radius + s.bounds[o]);
        if (meets) {
            ++met;
            ASSERT_EQ(seen[o], 1) << "object " << o << " missed, at " << p.x << " " << p.y << " "
                                  << p.z;
        }
    }
    (void)met;
}

TEST(ObjectGrid, VisitsEveryObjectASphereMayMeetOnce) {
    std::mt19937 rng(7);
    const Scene s = randomScene(rng, 2000);
    ObjectGrid grid;
    grid.build(s.objects, s.bounds);
    std::uniform_real_distribution<double> pos(-1.6, 1.6);
    std::uniform_real_distribution<double> radius(0.0, 0.4);
    std::size_t visited = 0;
    for (int q = 0; q < 300; ++q) {
        const Vec3 c(pos(rng), pos(rng), 0.2 * pos(rng));
        expectCovers(grid, s, c, radius(rng));
        grid.visit(c, 0.2, [&](int) { ++visited; });
    }
    expectCovers(grid, s, Vec3(90.0, -90.0, 0.0), 0.01); // the far one, alone in its cell
    // A query near the hand looks at the objects near it, not the scene: a 0.2 m sphere
    // visits some 120 of 2000 here (its box's cells, and the 41 objects on the list).
    EXPECT_LT(visited / 300, 300u);
}

TEST(ObjectGrid, FollowsObjectsAcrossCellsToTheFarListAndBack) {
    std::mt19937 rng(11);
    Scene s = randomScene(rng, 600);
    ObjectGrid grid;
    grid.build(s.objects, s.bounds);
    std::uniform_real_distribution<double> step(-0.04, 0.04);
    std::uniform_int_distribution<int> pick(0, 599);
    for (int round = 0; round < 400; ++round) {
        for (int k = 0; k < 20; ++k) {
            const int o = pick(rng);
            Vec3& p = s.objects[static_cast<std::size_t>(o)].world_from_object.position;
            switch (round % 50) {
            case 10:
                p = Vec3(2e7, 0.0, 0.0);
                break; // beyond the cells' range
            case 20:
                p = Vec3(std::numeric_limits<double>::quiet_NaN());
                break;
            case 30:
                p = Vec3(0.0, 0.0, 0.0);
                break; // back, all in one cell
            default:
                p += Vec3(step(rng), step(rng), step(rng));
                break;
            }
            grid.update(o, p);
        }
        std::uniform_real_distribution<double> pos(-1.6, 1.6);
        expectCovers(grid, s, Vec3(pos(rng), pos(rng), 0.0), 0.25);
        expectCovers(grid, s, Vec3(0.0), 0.05);
    }
}

TEST(ObjectGrid, AQueryFarFromEveryCellVisitsOnlyTheList) {
    std::mt19937 rng(3);
    const Scene s = randomScene(rng, 300);
    ObjectGrid grid;
    grid.build(s.objects, s.bounds);
    int visited = 0;
    grid.visit(Vec3(50.0, 50.0, 50.0), 0.2, [&](int o) {
        ++visited;
        EXPECT_GT(s.bounds[static_cast<std::size_t>(o)], ObjectGrid::kCell) << o;
    });
    EXPECT_EQ(visited, 6); // those larger than a cell (i % 50 == 7); the one 127 m away has a cell
}

} // namespace
} // namespace handd::model
