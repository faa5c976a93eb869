// Scene loads prepared off the loop: the checks of a LoadScene, the state they build, the limit.
// links: handd_runtime handd_sim
#include <climits>
#include <optional>

#include <gtest/gtest.h>

#include "daemon/runtime/runtime.hpp"
#include "daemon/runtime/scene_load.hpp"
#include "daemon/sim/scenario.hpp"
#include "daemon/sim/sim_devices.hpp"
#include "os/clock.hpp"

using namespace handd;

namespace {

constexpr std::int64_t kMs = 1'000'000;

v1::Control sceneOf(int objects, int first_id = 1) {
    v1::Control c;
    c.set_request_id(3);
    for (int i = 0; i < objects; ++i) {
        auto* o = c.mutable_load_scene()->add_objects();
        o->set_id(first_id + i);
        o->mutable_shape()->set_kind(v1::SHAPE_KIND_SPHERE);
        o->mutable_shape()->set_radius(0.02);
        o->mutable_world_from_object()->mutable_position()->set_x(1.0 + 0.05 * (i % 128));
        o->mutable_world_from_object()->mutable_position()->set_y(0.05 * (i / 128));
        o->mutable_world_from_object()->mutable_orientation()->set_w(1.0);
        o->set_mu_max(0.5);
    }
    return c;
}

} // namespace

TEST(SceneLoadLimit, GivesTheBurstThenOneEveryPeriod) {
    runtime::SceneLoadLimit limit(10.0, 4.0);
    std::int64_t retry = -1;
    const std::int64_t t0 = 5'000 * kMs;
    for (int i = 0; i < 4; ++i)
        EXPECT_TRUE(limit.tryTake(t0, retry)) << i;
    EXPECT_EQ(retry, 0);
    EXPECT_FALSE(limit.tryTake(t0, retry));
    EXPECT_EQ(retry, 100 * kMs); // one token a tenth of a second
    EXPECT_FALSE(limit.tryTake(t0 + 60 * kMs, retry));
    EXPECT_EQ(retry, 40 * kMs);
    EXPECT_TRUE(limit.tryTake(t0 + 100 * kMs, retry));
    EXPECT_FALSE(limit.tryTake(t0 + 100 * kMs, retry));
    // A long quiet spell refills to the burst, never beyond.
    for (int i = 0; i < 4; ++i)
        EXPECT_TRUE(limit.tryTake(t0 + 60'000 * kMs, retry)) << i;
    EXPECT_FALSE(limit.tryTake(t0 + 60'000 * kMs, retry));
}

TEST(SceneLoadLimit, AClockThatStepsBackGivesNothingExtra) {
    runtime::SceneLoadLimit limit(10.0, 1.0);
    std::int64_t retry = 0;
    EXPECT_TRUE(limit.tryTake(1'000 * kMs, retry));
    EXPECT_FALSE(limit.tryTake(500 * kMs, retry));
    EXPECT_FALSE(limit.tryTake(1'050 * kMs, retry));
    EXPECT_TRUE(limit.tryTake(1'100 * kMs, retry));
}

TEST(PrepareScene, BuildsTheStateTheLoopSwapsIn) {
    std::string error;
    auto scene = runtime::prepareScene(sceneOf(3, 7).load_scene(), error);
    ASSERT_TRUE(scene) << error;
    ASSERT_EQ(scene->state.objects.size(), 3u);
    EXPECT_EQ(scene->state.objects[2].id, 9);
    EXPECT_DOUBLE_EQ(scene->state.objects[1].world_from_object.position.x, 1.05);
    EXPECT_EQ(scene->state.hands[0].grasp.size(), 3u);
    EXPECT_EQ(scene->state.scratch.size(), 3u);
    EXPECT_EQ(scene->state.bounds.size(), 3u);
    EXPECT_EQ(scene->result.objects.size(), 3u);
    ASSERT_TRUE(scene->objects);
    EXPECT_EQ(scene->objects->size(), 3u);
    EXPECT_EQ((*scene->objects)[0].id, 7);
}

TEST(PrepareScene, RefusesWhatTheLoopWouldHaveRefused) {
    std::string error;
    v1::Control twice = sceneOf(3);
    twice.mutable_load_scene()->mutable_objects(2)->set_id(1);
    EXPECT_FALSE(runtime::prepareScene(twice.load_scene(), error));
    EXPECT_EQ(error, "objects[2].id: 1 is used twice");

    v1::Control flat = sceneOf(2);
    flat.mutable_load_scene()->mutable_objects(1)->mutable_shape()->set_radius(0.0);
    EXPECT_FALSE(runtime::prepareScene(flat.load_scene(), error));
    EXPECT_EQ(error.rfind("objects[1]: ", 0), 0u) << error;

    // -1 is the frames' "no object": the scene file's 0..INT32_MAX rule, with the index.
    v1::Control none = sceneOf(3);
    none.mutable_load_scene()->mutable_objects(1)->set_id(-1);
    EXPECT_FALSE(runtime::prepareScene(none.load_scene(), error));
    EXPECT_EQ(error, "objects[1]: object -1: id: expected an integer in 0..2147483647");
    none.mutable_load_scene()->mutable_objects(1)->set_id(INT32_MIN);
    EXPECT_FALSE(runtime::prepareScene(none.load_scene(), error));
    EXPECT_EQ(error.rfind("objects[1]: ", 0), 0u) << error;
    none.mutable_load_scene()->mutable_objects(1)->set_id(0);
    none.mutable_load_scene()->mutable_objects(2)->set_id(INT32_MAX);
    EXPECT_TRUE(runtime::prepareScene(none.load_scene(), error)) << error;

    EXPECT_FALSE(runtime::prepareScene(sceneOf(16385).load_scene(), error));
    EXPECT_EQ(error, "scene has more than 16384 objects");
    EXPECT_TRUE(runtime::prepareScene(sceneOf(16384).load_scene(), error)) << error;
}

TEST(RuntimeSceneLoads, BeyondTheBurstAreRefusedWithWhenToRetry) {
    runtime::RuntimeConfig config;
    config.rate_hz = 500.0;
    config.model.hands[0] = model::HandGeometry::defaults();
    config.scene = sim::makeScenario("still-hand")->scene();
    runtime::Runtime rt(config, sim::makeGlove("still-hand"), sim::makeTracker("still-hand"));
    rt.start();
    int ok = 0;
    std::string refusal;
    // Far more than the burst, all arrived at once: the limit counts arrivals, so however long
    // this host takes to answer each, the burst and no more goes.
    const std::int64_t arrived_ns = os::monotonicNs();
    for (int i = 0; i < 12; ++i) {
        const auto reply = rt.control(sceneOf(2 + i), arrived_ns);
        if (reply.ok()) {
            ++ok;
            EXPECT_EQ(reply.message(), "scene loaded: " + std::to_string(2 + i) + " objects");
        } else if (refusal.empty()) {
            refusal = reply.message();
        }
    }
    EXPECT_EQ(ok, 4);
    EXPECT_EQ(refusal.rfind("scene loads are limited to 10 a second: retry in ", 0), 0u) << refusal;
    // What the last accepted load said is what new clients are told.
    const v1::Welcome w = rt.welcome();
    EXPECT_EQ(w.scene().objects_size(), 5);
    // Other controls are not limited.
    v1::Control reset;
    reset.mutable_reset_contacts();
    for (int i = 0; i < 20; ++i)
        EXPECT_TRUE(rt.control(reset).ok()) << i;
    rt.stop();
}

namespace {

v1::Control setNumber(v1::Parameter p, double v, std::optional<int> object = std::nullopt) {
    v1::Control c;
    c.mutable_set_parameter()->set_parameter(p);
    c.mutable_set_parameter()->set_number(v);
    if (object)
        c.mutable_set_parameter()->set_object_id(*object);
    return c;
}

} // namespace

// A reload's controls go in one request: all of them, or, when the loop refuses any, none.
// Its scene is the operator's and passes the clients' limit.
TEST(RuntimeSceneLoads, AReloadAppliesAllOrNothingAndItsSceneIsNotLimited) {
    runtime::RuntimeConfig config;
    config.rate_hz = 500.0;
    config.model.hands[0] = model::HandGeometry::defaults();
    config.scene = sim::makeScenario("still-hand")->scene();
    runtime::Runtime rt(config, sim::makeGlove("still-hand"), sim::makeTracker("still-hand"));
    rt.start();
    const double kt_before = rt.welcome().params().kt();
    const int objects_before = rt.welcome().scene().objects_size();
    // One good parameter, one the loop refuses (no such object), and a scene: nothing applies.
    auto reply = rt.controlAll({setNumber(v1::PARAMETER_KT, 0.25),
                                setNumber(v1::PARAMETER_MU_MAX, 0.3, 999), sceneOf(3, 50)});
    EXPECT_FALSE(reply.ok());
    EXPECT_NE(reply.message().find("nothing of the reload applied"), std::string::npos)
        << reply.message();
    EXPECT_EQ(rt.welcome().params().kt(), kt_before);
    EXPECT_EQ(rt.welcome().scene().objects_size(), objects_before);

    // The clients' burst spent, a reload's scene still goes, with its parameters.
    const std::int64_t arrived_ns = os::monotonicNs();
    for (int i = 0; i < 4; ++i)
        EXPECT_TRUE(rt.control(sceneOf(2), arrived_ns).ok()) << i;
    ASSERT_FALSE(rt.control(sceneOf(2), arrived_ns).ok()) << "the clients' limit holds";
    reply = rt.controlAll({setNumber(v1::PARAMETER_KT, 0.25), sceneOf(3, 50)});
    EXPECT_TRUE(reply.ok()) << reply.message();
    EXPECT_EQ(rt.welcome().params().kt(), 0.25);
    ASSERT_EQ(rt.welcome().scene().objects_size(), 3);
    EXPECT_EQ(rt.welcome().scene().objects(0).id(), 50);
    rt.stop();
}
