// handd-dds's parts without a daemon: the object topics' schedules, µmax, the status counters,
// the name cache and the settings' refusals (docs/dds.md).
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "clients/dds/bridge/config.hpp"
#include "clients/dds/bridge/daemon_view.hpp"
#include "clients/dds/bridge/messages.hpp"
#include "clients/dds/bridge/names.hpp"
#include "clients/dds/bridge/object_schedule.hpp"

namespace handd::testing {
namespace {

constexpr std::int64_t kMs = 1'000'000;

std::vector<int> sorted(std::vector<int> v) {
    std::sort(v.begin(), v.end());
    return v;
}

// A scene replaced is sent whole once; then only what changed, plus the round robin's slice:
// 1,000 objects refreshed at 1 Hz by 100 Hz samples are 10 a sample, each object once a second.
TEST(DdsObjects, ScheduleSendsTheChangedAndRefreshesTheRestOncePerPeriod) {
    dds::ObjectSchedule schedule;
    schedule.configure(1.0);
    schedule.replaced(1000);
    std::int64_t t = 1000 * kMs;
    EXPECT_EQ(schedule.take(t).size(), 1000U);
    t += 10 * kMs;
    schedule.changed(500);
    schedule.changed(700);
    schedule.changed(500); // twice between samples: once in it
    const std::vector<int> first = schedule.take(t);
    ASSERT_EQ(first.size(), 2U + 10U);
    EXPECT_EQ(first[0], 500);
    EXPECT_EQ(first[1], 700);
    for (int i = 0; i < 10; ++i)
        EXPECT_EQ(first[2 + i], i);
    // Over one period every object is carried at least once, none beyond its share.
    std::vector<int> seen(1000, 0);
    for (const int i : first)
        ++seen[i];
    for (int k = 1; k < 100; ++k) {
        t += 10 * kMs;
        const std::vector<int>& picked = schedule.take(t);
        EXPECT_LE(picked.size(), 10U);
        for (const int i : picked)
            ++seen[i];
    }
    for (int i = 0; i < 1000; ++i)
        EXPECT_GE(seen[i], 1) << "object " << i << " not refreshed within a second";
    // A changed object the round robin also reaches is in the sample once.
    t += 10 * kMs;
    schedule.changed(0);
    EXPECT_EQ(sorted(schedule.take(t)), (std::vector<int>{0, 1, 2, 3, 4, 5, 6, 7, 8, 9}));
    // Out of range (an id the kept scene lacks: indexOf -1) is ignored.
    schedule.changed(-1);
    schedule.changed(1000);
    t += 1 * kMs;
    EXPECT_EQ(schedule.take(t).size(), 1U); // 1 ms: one object's share
}

TEST(DdsObjects, ScheduleOfRefreshZeroSendsEveryObjectEverySample) {
    dds::ObjectSchedule schedule;
    schedule.configure(0.0);
    schedule.replaced(50);
    EXPECT_EQ(schedule.take(1 * kMs).size(), 50U);
    EXPECT_EQ(schedule.take(2 * kMs).size(), 50U);
    schedule.changed(3);
    EXPECT_EQ(schedule.take(3 * kMs).size(), 50U);
}

v1::ObjectFrame grasped(std::int32_t id, v1::GraspState grasp, std::uint32_t hand = 0) {
    v1::ObjectFrame o;
    o.set_id(id);
    o.set_grasp(grasp);
    o.set_hand(hand);
    return o;
}

// Contacts carry the objects held and, once, those released: not every object of the scene.
TEST(DdsObjects, GraspSetHoldsTheGraspedAndSaysEachReleaseOnce) {
    dds::GraspSet grasps;
    google::protobuf::RepeatedPtrField<v1::ObjectFrame> scene;
    for (int id = 1; id <= 1000; ++id)
        *scene.Add() = grasped(id, id == 40 ? v1::GRASP_STATE_GRASPING : v1::GRASP_STATE_FREE_HAND);
    grasps.replaced(scene);
    auto objects = grasps.take();
    ASSERT_EQ(objects.size(), 1U);
    EXPECT_EQ(objects[0].id_, 40);
    EXPECT_EQ(objects[0].grasp_, v1::GRASP_STATE_GRASPING);
    grasps.changed(grasped(7, v1::GRASP_STATE_SECURE_GRASP, 1));
    grasps.changed(grasped(40, v1::GRASP_STATE_FREE_HAND));
    grasps.changed(grasped(9, v1::GRASP_STATE_FREE_HAND)); // moved, never held: not listed
    objects = grasps.take();
    ASSERT_EQ(objects.size(), 2U);
    EXPECT_EQ(objects[0].id_, 7);
    EXPECT_EQ(objects[0].grasp_, v1::GRASP_STATE_SECURE_GRASP);
    EXPECT_EQ(objects[0].hand_, 1U);
    EXPECT_EQ(objects[1].id_, 40);
    EXPECT_EQ(objects[1].grasp_, v1::GRASP_STATE_FREE_HAND);
    objects = grasps.take(); // the release said once
    ASSERT_EQ(objects.size(), 1U);
    EXPECT_EQ(objects[0].id_, 7);
    // A new scene without object 7: released.
    google::protobuf::RepeatedPtrField<v1::ObjectFrame> other;
    *other.Add() = grasped(100, v1::GRASP_STATE_FREE_HAND);
    grasps.replaced(other);
    objects = grasps.take();
    ASSERT_EQ(objects.size(), 1U);
    EXPECT_EQ(objects[0].id_, 7);
    EXPECT_EQ(objects[0].grasp_, v1::GRASP_STATE_FREE_HAND);
}

v1::Welcome welcomeWith(double object_mu_max) {
    v1::Welcome welcome;
    welcome.mutable_params()->set_mu_max(0.5);
    v1::Object& o = *welcome.mutable_scene()->add_objects();
    o.set_id(1);
    o.set_mu_max(object_mu_max);
    v1::Object& other = *welcome.mutable_scene()->add_objects();
    other.set_id(2);
    other.set_mu_max(0.9);
    v1::DeviceStatus& glove = *welcome.add_devices();
    glove.set_role(v1::DEVICE_ROLE_GLOVE);
    glove.set_spec("sim:roll-sphere");
    glove.set_samples(11);
    glove.set_sample_rate_hz(110.0);
    return welcome;
}

// A frictionless object (mu_max = 0, allowed) is one on the wire without mu_max (proto3): the
// daemon always sends the effective value, so 0 is the object's own.
TEST(DdsDaemonView, MuMaxZeroIsTheObjectsOwn) {
    const v1::Welcome sent = welcomeWith(0.0);
    v1::Welcome welcome;
    ASSERT_TRUE(welcome.ParseFromString(sent.SerializeAsString()));
    dds::DaemonView view;
    view.welcome(welcome, "unix:/x");
    EXPECT_EQ(view.muMax(1), 0.0);
    EXPECT_EQ(view.muMax(2), 0.9);
    EXPECT_EQ(view.muMax(3), 0.5); // an id the scene lacks: the default
    dds::Names names("p_", "world");
    dds::SceneBuilder scene;
    scene.fill(view, names, 0);
    ASSERT_EQ(scene.sample().objects_._length, 2U);
    EXPECT_EQ(scene.sample().objects_._buffer[0].mu_max_, 0.0);
    EXPECT_EQ(scene.sample().objects_._buffer[1].mu_max_, 0.9);
}

// The devices' counters come from the daemon's status replies, not the Welcome alone.
TEST(DdsDaemonView, StatusReplyRefreshesTheDevicesCounters) {
    dds::DaemonView view;
    view.welcome(welcomeWith(0.3), "unix:/x");
    v1::Frame frame;
    frame.mutable_glove()->set_valid(true);
    frame.mutable_glove()->set_age_ns(1234);
    view.frame(frame);
    v1::Status status;
    v1::DeviceStatus& glove = *status.add_devices();
    glove.set_role(v1::DEVICE_ROLE_GLOVE);
    glove.set_spec("sim:roll-sphere");
    glove.set_samples(611);
    glove.set_errors(3);
    glove.set_resyncs(4);
    glove.set_reconnects(5);
    glove.set_sample_rate_hz(99.9986);
    glove.set_last_sample_age_ns(99999);
    view.status(status);
    ASSERT_EQ(view.devices().size(), 1U);
    const v1::DeviceStatus& d = view.devices()[0];
    EXPECT_EQ(d.samples(), 611U);
    EXPECT_EQ(d.errors(), 3U);
    EXPECT_EQ(d.resyncs(), 4U);
    EXPECT_EQ(d.reconnects(), 5U);
    EXPECT_EQ(d.sample_rate_hz(), 99.9986);
    EXPECT_EQ(d.last_sample_age_ns(), 1234); // the frames' age, fresher
    dds::Names names("p_", "world");
    dds::StatusBuilder builder;
    builder.fill(view, names, 0, 0, 0);
    ASSERT_EQ(builder.sample().devices_._length, 1U);
    EXPECT_EQ(builder.sample().devices_._buffer[0].samples_, 611U);
    EXPECT_TRUE(builder.sample().daemon_connected_);
    builder.fill(view, names, 0, 0, 0, /*silent=*/true);
    EXPECT_FALSE(builder.sample().daemon_connected_);
}

// Scenes of ever new ids do not grow the frame-name cache: a scene change drops the others.
TEST(DdsNames, ObjectNamesOfAnOldSceneArePruned) {
    dds::Names names("p_", "world");
    for (int id = 0; id < 1000; ++id)
        names.object(id);
    EXPECT_EQ(names.object(5), "p_object_5");
    names.pruneObjects([](std::int32_t id) { return id >= 990; });
    EXPECT_EQ(names.objectNames(), 10U);
    EXPECT_EQ(names.object(995), "p_object_995");
    EXPECT_EQ(names.objectNames(), 10U);
}

void expectRefused(const std::string& text, const std::string& says) {
    try {
        dds::parseConfig(text, "bad.toml");
        ADD_FAILURE() << "accepted: " << text;
    } catch (const dds::BridgeConfigError& e) {
        EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
    }
}

// ROS 2's topic name rules and tf2's frame ids: what ros2 and RViz cannot use is refused.
TEST(DdsConfig, NamesRos2AndTf2RefuseAreRefused) {
    expectRefused("[topics.status]\nname = \"/\"",
                  "topics.status.name: '/': must not end with '/'");
    expectRefused("[topics.status]\nname = \"js/\"", "topics.status.name: 'js/': must not end");
    expectRefused("[topics.markers]\nname = \"viz/2d\"",
                  "topics.markers.name: 'viz/2d': a name token must not start with a digit");
    expectRefused("[topics.markers]\nname = \"/1abc\"", "a name token must not start with a digit");
    expectRefused("namespace = \"1abc/\"", "namespace: '1abc/'");
    expectRefused("namespace = \"lab/\"", "namespace: 'lab/': must not end with '/'");
    expectRefused("namespace = \"lab/2\"", "namespace: 'lab/2': a name token must not start");
    expectRefused("world_frame = \"/world\"",
                  "world_frame: '/world': tf2 frame ids must not start with '/'");
    expectRefused("frame_prefix = \"/\"", "frame_prefix: '/': tf2 frame ids must not start");
    // rmw's 247 characters, the namespace's included.
    expectRefused("[topics.scene]\nname = \"" + std::string(245, 's') + "\"",
                  "topics.scene.name: '/handd/sss");
    EXPECT_NO_THROW(dds::parseConfig(
        "namespace = \"\"\n[topics.scene]\nname = \"" + std::string(245, 's') + "\"", "ok.toml"));
    // What ROS 2 takes still passes: an absolute name, a nested one, the root namespace,
    // digits inside a token, a frame id that starts with a digit (tf2 takes it).
    const dds::BridgeConfig c = dds::parseConfig(R"(
namespace = "/"
world_frame = "2nd_world"
frame_prefix = "s2/"
[topics.markers]
name = "viz/markers_2"
[topics.status]
name = "/lab/status"
)",
                                                 "ok.toml");
    EXPECT_EQ(c.ns, "/");
    EXPECT_EQ(c.topic(dds::TopicId::Markers).ros_name, "viz/markers_2");
    EXPECT_NO_THROW(dds::parseConfig("namespace = \"\"", "ok.toml"));
    EXPECT_NO_THROW(dds::parseConfig("namespace = \"/lab/left\"", "ok.toml"));
}

// Status is a heartbeat: its rate 0 would mean never, so it is refused, not "every tick".
TEST(DdsConfig, StatusRateZeroIsRefused) {
    expectRefused("[topics.status]\nrate_hz = 0", "topics.status.rate_hz: must be above 0");
    EXPECT_EQ(dds::parseConfig("[topics.status]\nrate_hz = 0.2", "ok.toml")
                  .topic(dds::TopicId::Status)
                  .rate_hz,
              0.2);
    // The other streams keep 0 as every tick.
    EXPECT_EQ(dds::parseConfig("[topics.contacts]\nrate_hz = 0", "ok.toml")
                  .topic(dds::TopicId::Contacts)
                  .rate_hz,
              0.0);
}

TEST(DdsConfig, ObjectsRefreshRateOfTheObjectTopics) {
    const dds::BridgeConfig c =
        dds::parseConfig("[topics.tf]\nobjects_refresh_hz = 0\n[topics.markers]\n"
                         "objects_refresh_hz = 0.5\n",
                         "ok.toml");
    EXPECT_EQ(c.topic(dds::TopicId::Tf).objects_refresh_hz, 0.0);
    EXPECT_EQ(c.topic(dds::TopicId::Markers).objects_refresh_hz, 0.5);
    EXPECT_EQ(dds::defaultConfig().topic(dds::TopicId::Tf).objects_refresh_hz, 1.0);
    expectRefused("[topics.tf]\nobjects_refresh_hz = -1", "topics.tf.objects_refresh_hz");
    expectRefused("[topics.joint_states]\nobjects_refresh_hz = 1",
                  "topics.joint_states.objects_refresh_hz: unknown key");
}

// A directory given as --config is refused (exit 2 in main), as handd refuses one, instead of
// reading as an empty file and starting on the defaults (domain 0).
TEST(DdsConfig, ADirectoryIsNoConfigFile) {
    const std::string dir = ::testing::TempDir() + "dds_config_dir";
    std::filesystem::create_directories(dir);
    try {
        dds::loadConfig(dir);
        ADD_FAILURE() << "a directory was read as a config";
    } catch (const dds::BridgeConfigError& e) {
        EXPECT_EQ(std::string(e.what()), dir + ": not a regular file (a directory)");
    }
    const std::string file = dir + "/ok.toml";
    std::ofstream(file) << "domain_id = 9\n";
    EXPECT_EQ(dds::loadConfig(file).domain_id, 9U);
    EXPECT_THROW(dds::loadConfig(dir + "/missing.toml"), dds::BridgeConfigError);
    std::filesystem::remove_all(dir);
}

} // namespace
} // namespace handd::testing
