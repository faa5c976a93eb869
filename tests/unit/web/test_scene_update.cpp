// handd-web's scene update: each object of a frame drawn with its shape, found by id.
// links: handd_web_core
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "clients/web/core/scene_update.hpp"

using namespace handd;

namespace {

v1::Object object(int id, v1::ShapeKind kind, double a, double b, double c) {
    v1::Object o;
    o.set_id(id);
    auto& s = *o.mutable_shape();
    s.set_kind(kind);
    if (kind == v1::SHAPE_KIND_BOX) {
        s.mutable_half_extents()->set_x(a);
        s.mutable_half_extents()->set_y(b);
        s.mutable_half_extents()->set_z(c);
    } else {
        s.set_radius(a);
        s.set_half_height(b);
    }
    return o;
}

v1::ObjectFrame at(int id, double x, bool grasped = false) {
    v1::ObjectFrame o;
    o.set_id(id);
    o.mutable_world_from_object()->mutable_position()->set_x(x);
    o.mutable_world_from_object()->mutable_orientation()->set_w(1.0);
    if (grasped)
        o.set_grasp(v1::GRASP_STATE_SECURE_GRASP);
    return o;
}

const foxglove::SceneEntity& objectsEntity(const foxglove::SceneUpdate& u) {
    for (const auto& e : u.entities())
        if (e.id() == "objects")
            return e;
    ADD_FAILURE() << "no objects entity";
    return u.entities(0);
}

// What the update drew, primitive by primitive: kind, size and x of its pose.
struct Drawn {
    int kind;
    double sx, sy, sz, x;
    bool operator==(const Drawn&) const = default;
};

std::vector<Drawn> drawn(const foxglove::SceneEntity& e) {
    std::vector<Drawn> out;
    for (const auto& s : e.spheres())
        out.push_back({0, s.size().x(), s.size().y(), s.size().z(), s.pose().position().x()});
    for (const auto& c : e.cylinders())
        out.push_back({1, c.size().x(), c.size().y(), c.size().z(), c.pose().position().x()});
    for (const auto& c : e.cubes())
        out.push_back({2, c.size().x(), c.size().y(), c.size().z(), c.pose().position().x()});
    return out;
}

} // namespace

TEST(SceneUpdate, ObjectsFindTheirShapesByIdInAnyOrder) {
    v1::Welcome welcome;
    *welcome.mutable_scene()->add_objects() = object(7, v1::SHAPE_KIND_SPHERE, 0.01, 0, 0);
    *welcome.mutable_scene()->add_objects() = object(3, v1::SHAPE_KIND_BOX, 0.01, 0.02, 0.03);
    *welcome.mutable_scene()->add_objects() = object(11, v1::SHAPE_KIND_CYLINDER, 0.02, 0.05, 0);
    v1::Frame frame;
    *frame.add_objects() = at(11, 0.3);
    *frame.add_objects() = at(99, 0.9); // in no scene: not drawn
    *frame.add_objects() = at(7, 0.1, true);
    *frame.add_objects() = at(3, 0.2);
    foxglove::SceneUpdate update;
    buildSceneUpdate(welcome, web::SceneShapes(welcome.scene()), frame, update);
    const foxglove::SceneEntity& e = objectsEntity(update);
    ASSERT_EQ(e.spheres_size(), 1);
    ASSERT_EQ(e.cubes_size(), 1);
    ASSERT_EQ(e.cylinders_size(), 1);
    EXPECT_DOUBLE_EQ(e.spheres(0).size().x(), 0.02);
    EXPECT_DOUBLE_EQ(e.spheres(0).pose().position().x(), 0.1);
    EXPECT_DOUBLE_EQ(e.spheres(0).color().g(), 0.8); // grasped
    EXPECT_DOUBLE_EQ(e.cubes(0).size().y(), 0.04);
    EXPECT_DOUBLE_EQ(e.cubes(0).size().z(), 0.06);
    EXPECT_DOUBLE_EQ(e.cubes(0).pose().position().x(), 0.2);
    EXPECT_DOUBLE_EQ(e.cubes(0).color().g(), 0.55); // not grasped
    EXPECT_DOUBLE_EQ(e.cylinders(0).size().x(), 0.04);
    EXPECT_DOUBLE_EQ(e.cylinders(0).size().z(), 0.1);
    EXPECT_DOUBLE_EQ(e.cylinders(0).pose().position().x(), 0.3);
}

// Random scenes, ids repeated among them, and frames in any order with ids of no scene: the
// same primitives as a walk through the scene for each object, its last entry of the id.
TEST(SceneUpdate, AsAWalkThroughTheSceneForEachObject) {
    std::mt19937 rng(23);
    std::uniform_int_distribution<int> id(-50, 250), kind(0, 2);
    std::uniform_real_distribution<double> size(0.001, 0.1);
    for (int round = 0; round < 20; ++round) {
        v1::Welcome welcome;
        for (int i = 0; i < 300; ++i)
            *welcome.mutable_scene()->add_objects() =
                object(id(rng), static_cast<v1::ShapeKind>(kind(rng) + 1), size(rng), size(rng),
                       size(rng));
        v1::Frame frame;
        for (int i = 0; i < 200; ++i)
            *frame.add_objects() = at(id(rng), 0.01 * i);
        foxglove::SceneUpdate update;
        buildSceneUpdate(welcome, web::SceneShapes(welcome.scene()), frame, update);

        foxglove::SceneUpdate expected;
        auto& e = *expected.add_entities();
        for (const auto& f : frame.objects()) {
            const v1::Object* found = nullptr;
            for (const auto& o : welcome.scene().objects())
                if (o.id() == f.id())
                    found = &o;
            if (found == nullptr)
                continue;
            const v1::Shape& k = found->shape();
            const double x = f.world_from_object().position().x();
            if (k.kind() == v1::SHAPE_KIND_SPHERE) {
                auto& s = *e.add_spheres();
                s.mutable_size()->set_x(2 * k.radius());
                s.mutable_size()->set_y(2 * k.radius());
                s.mutable_size()->set_z(2 * k.radius());
                s.mutable_pose()->mutable_position()->set_x(x);
            } else if (k.kind() == v1::SHAPE_KIND_CYLINDER) {
                auto& c = *e.add_cylinders();
                c.mutable_size()->set_x(2 * k.radius());
                c.mutable_size()->set_y(2 * k.radius());
                c.mutable_size()->set_z(2 * k.half_height());
                c.mutable_pose()->mutable_position()->set_x(x);
            } else {
                auto& c = *e.add_cubes();
                c.mutable_size()->set_x(2 * k.half_extents().x());
                c.mutable_size()->set_y(2 * k.half_extents().y());
                c.mutable_size()->set_z(2 * k.half_extents().z());
                c.mutable_pose()->mutable_position()->set_x(x);
            }
        }
        const std::vector<Drawn> want = drawn(e);
        ASSERT_GT(want.size(), 20u);
        EXPECT_EQ(drawn(objectsEntity(update)), want) << "round " << round;
    }
}

// A new scene's shapes replace the old ones whole.
TEST(SceneUpdate, AssignedShapesAreTheNewScenesOnly) {
    v1::Scene first, second;
    *first.add_objects() = object(1, v1::SHAPE_KIND_SPHERE, 0.01, 0, 0);
    *first.add_objects() = object(2, v1::SHAPE_KIND_SPHERE, 0.02, 0, 0);
    *second.add_objects() = object(2, v1::SHAPE_KIND_BOX, 0.03, 0.03, 0.03);
    web::SceneShapes shapes(first);
    ASSERT_NE(shapes.find(1), nullptr);
    EXPECT_DOUBLE_EQ(shapes.find(1)->radius(), 0.01);
    shapes.assign(second);
    EXPECT_EQ(shapes.find(1), nullptr);
    ASSERT_NE(shapes.find(2), nullptr);
    EXPECT_EQ(shapes.find(2)->kind(), v1::SHAPE_KIND_BOX);
    EXPECT_EQ(shapes.find(3), nullptr);
    EXPECT_EQ(web::SceneShapes().find(0), nullptr);
}
