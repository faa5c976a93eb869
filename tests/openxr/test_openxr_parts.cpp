// The layer's parts alone: the ring's nearest frame and its one-frame extrapolation, the health
// rules that set isActive and the flags, the placement in the base space, the config file.
#include <cstdio>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "clients/openxr/hand_ring.hpp"
#include "clients/openxr/joint_locations.hpp"
#include "clients/openxr/layer_config.hpp"

namespace {

using namespace handd::openxr;

HandSample sampleAt(std::int64_t tick_ns, double x) {
    HandSample s;
    s.tick_ns = tick_ns;
    s.glove_valid = s.tracker_valid = true;
    s.glove_stale = s.tracker_stale = false;
    for (int j = 0; j < kJoints; ++j) {
        s.joints[static_cast<std::size_t>(j)].position = {x, 0.01 * j, 0.0};
        s.joints[static_cast<std::size_t>(j)].orientation =
            glm::angleAxis(x, glm::dvec3(0.0, 0.0, 1.0));
        s.joints[static_cast<std::size_t>(j)].radius = 0.01;
    }
    return s;
}

TEST(OpenXrRing, GivesTheNearestFrameAndTheOlderOfTwoEquallyNear) {
    HandRing ring;
    HandSample out;
    EXPECT_EQ(ring.sampleAt(5, out), Pick::None);
    for (int i = 0; i < 10; ++i)
        ring.push(sampleAt(1000 + 10 * i, 0.1 * i));
    ring.push(sampleAt(1050, 9.0)); // not newer: dropped
    EXPECT_EQ(ring.size(), 10u);
    EXPECT_EQ(ring.sampleAt(1033, out), Pick::Nearest);
    EXPECT_EQ(out.tick_ns, 1030);
    EXPECT_EQ(ring.sampleAt(1036, out), Pick::Nearest);
    EXPECT_EQ(out.tick_ns, 1040);
    EXPECT_EQ(ring.sampleAt(1045, out), Pick::Nearest);
    EXPECT_EQ(out.tick_ns, 1040);
    EXPECT_EQ(ring.sampleAt(1090, out), Pick::Nearest);
    EXPECT_EQ(out.tick_ns, 1090);
    EXPECT_EQ(ring.sampleAt(990, out), Pick::Nearest); // a frame period before the oldest
    EXPECT_EQ(out.tick_ns, 1000);
}

TEST(OpenXrRing, KeepsTheNewestWhenFull) {
    HandRing ring;
    for (std::size_t i = 0; i < HandRing::kCapacity + 7; ++i)
        ring.push(sampleAt(static_cast<std::int64_t>(i) * 10, 0.0));
    EXPECT_EQ(ring.size(), HandRing::kCapacity);
    HandSample out;
    EXPECT_EQ(ring.sampleAt(70, out), Pick::Nearest);
    EXPECT_EQ(out.tick_ns, 70); // the 7 oldest gone
    EXPECT_EQ(ring.sampleAt(0, out), Pick::None);
    EXPECT_EQ(ring.newest().tick_ns, static_cast<std::int64_t>(HandRing::kCapacity + 6) * 10);
}

// A time the ring's frames no longer cover is not answered from the oldest kept frame.
TEST(OpenXrRing, GivesNothingForATimeBeforeTheOldestKeptFrame) {
    HandRing ring;
    for (std::size_t i = 0; i < HandRing::kCapacity + 100; ++i)
        ring.push(sampleAt(static_cast<std::int64_t>(i) * 10, 0.0));
    const std::int64_t oldest = 1000; // the 100 oldest gone
    HandSample out;
    EXPECT_EQ(ring.sampleAt(oldest, out), Pick::Nearest);
    EXPECT_EQ(out.tick_ns, oldest);
    EXPECT_EQ(out.frame_period_ns, 10);
    EXPECT_EQ(ring.sampleAt(oldest - 10, out), Pick::Nearest); // within a frame period
    EXPECT_EQ(out.tick_ns, oldest);
    EXPECT_EQ(ring.sampleAt(oldest - 11, out), Pick::None);
    EXPECT_EQ(ring.sampleAt(oldest - 500, out), Pick::None);
    // With one frame there is no period: nothing before it.
    HandRing one;
    one.push(sampleAt(1000, 0.0));
    EXPECT_EQ(one.sampleAt(1000, out), Pick::Nearest);
    EXPECT_EQ(one.sampleAt(999, out), Pick::None);
    // A hand located at such a time is inactive.
    EXPECT_FALSE(
        handHealth(out, ring.sampleAt(oldest - 500, out), oldest - 500, oldest - 500, LayerConfig{})
            .active);
}

TEST(OpenXrRing, ExtrapolatesAtMostOneFrame) {
    HandRing ring;
    ring.push(sampleAt(1000, 0.2));
    ring.push(sampleAt(1010, 0.3));
    HandSample out;
    EXPECT_EQ(ring.sampleAt(1005 + 10, out), Pick::Extrapolated); // half a frame on
    EXPECT_NEAR(out.joints[3].position.x, 0.35, 1e-12);
    EXPECT_NEAR(glm::angle(out.joints[3].orientation), 0.35, 1e-9);
    EXPECT_EQ(out.tick_ns, 1015);
    EXPECT_EQ(ring.sampleAt(1010 + 500, out), Pick::Extrapolated); // capped at one frame
    EXPECT_NEAR(out.joints[3].position.x, 0.4, 1e-12);
    EXPECT_NEAR(glm::angle(out.joints[3].orientation), 0.4, 1e-9);
    EXPECT_EQ(out.tick_ns, 1020);
}

TEST(OpenXrHealth, FollowsTheDevicesAndTheFramesAge) {
    LayerConfig config;
    config.max_frame_age_ns = 100;
    config.tracker_lost_after_ns = 50;
    HandSample s = sampleAt(1000, 0.0);
    HandHealth h = handHealth(s, Pick::Nearest, 1050, 1050, config);
    EXPECT_TRUE(h.active && h.wrist_tracked && h.fingers_tracked);
    EXPECT_FALSE(handHealth(s, Pick::Nearest, 1101, 1101, config).active); // too far from the time
    EXPECT_FALSE(handHealth(s, Pick::Nearest, 899, 899, config).active);
    EXPECT_FALSE(handHealth(s, Pick::None, 1000, 1000, config).active);
    s.glove_stale = true;
    h = handHealth(s, Pick::Nearest, 1000, 1000, config);
    EXPECT_TRUE(h.active && h.wrist_tracked && !h.fingers_tracked);
    s.glove_stale = false;
    s.tracker_stale = true;
    s.tracker_age_ns = 50;
    h = handHealth(s, Pick::Nearest, 1000, 1000, config);
    EXPECT_TRUE(h.active && !h.wrist_tracked && !h.fingers_tracked);
    s.tracker_age_ns = 51; // lost
    EXPECT_FALSE(handHealth(s, Pick::Nearest, 1000, 1000, config).active);
    s = sampleAt(1000, 0.0);
    s.tracker_valid = false;
    EXPECT_FALSE(handHealth(s, Pick::Nearest, 1000, 1000, config).active);
}

// Frames that stop coming leave the held pose valid until max_frame_age, but tracked only
// while the newest is within handd's stale bound of now (four frame periods, >= 20 ms); a time
// at or before a frame within that bound of it; a predicted display time up to 100 ms past now.
TEST(OpenXrHealth, AFrameFarFromTheTimeIsValidNotTracked) {
    const LayerConfig config; // max_frame_age 500 ms
    HandSample s = sampleAt(1'000'000'000, 0.0);
    s.frame_period_ns = 1'000'000; // 1 kHz: the 20 ms floor
    EXPECT_EQ(trackedWithinNs(s), 20'000'000);
    constexpr std::int64_t ms = 1'000'000;
    // (the time asked, now), after the frame's tick: a time after it is past the newest frame
    // (extrapolated), one before it among the frames kept (the nearest)
    const auto at = [&](std::int64_t t, std::int64_t now) {
        return handHealth(s, t > 0 ? Pick::Extrapolated : Pick::Nearest, s.tick_ns + t,
                          s.tick_ns + now, config);
    };
    // Fresh frames: the frame's own time, a past time 20 ms before it, display times predicted
    // 40 and 100 ms ahead (what an application asks for every frame).
    for (const auto& [t, now] : std::vector<std::pair<std::int64_t, std::int64_t>>{
             {0, 0}, {-20 * ms, 1 * ms}, {41 * ms, 1 * ms}, {101 * ms, 1 * ms}}) {
        const HandHealth h = at(t, now);
        EXPECT_TRUE(h.active && h.wrist_tracked && h.fingers_tracked) << t << " " << now;
    }
    // Frames that stopped 21 and 30 ms ago, asked for now and predicted; a past time further
    // than 20 ms before its frame; predictions beyond 100 ms.
    for (const auto& [t, now] :
         std::vector<std::pair<std::int64_t, std::int64_t>>{{21 * ms, 21 * ms},
                                                            {30 * ms, 30 * ms},
                                                            {60 * ms, 30 * ms},
                                                            {-30 * ms, 1 * ms},
                                                            {102 * ms, 1 * ms},
                                                            {400 * ms, 1 * ms},
                                                            {500 * ms, 500 * ms}}) {
        const HandHealth h = at(t, now);
        EXPECT_TRUE(h.active) << t << " " << now;
        EXPECT_FALSE(h.wrist_tracked || h.fingers_tracked) << t << " " << now;
    }
    EXPECT_FALSE(at(500 * ms + 1, 1 * ms).active);
    // A past time just after the frame nearest it, asked for 100 ms later: its distance from
    // that frame counts, not that frame's age (the frames after it are kept too).
    EXPECT_TRUE(handHealth(s, Pick::Nearest, s.tick_ns + ms / 2, s.tick_ns + 100 * ms, config)
                    .wrist_tracked);
    s.frame_period_ns = 10 * ms; // 100 Hz: four periods
    EXPECT_EQ(trackedWithinNs(s), 40 * ms);
    EXPECT_TRUE(at(40 * ms, 40 * ms).wrist_tracked);
    EXPECT_FALSE(at(40 * ms + 1, 40 * ms + 1).wrist_tracked);
    EXPECT_TRUE(at(-40 * ms, 0).wrist_tracked);
    EXPECT_FALSE(at(-40 * ms - 1, 0).wrist_tracked);
}

TEST(OpenXrLocations, PlacesTheSceneInTheBaseSpaceThroughTheStage) {
    LayerConfig config;
    config.world_from_stage_rotation = glm::angleAxis(glm::radians(90.0), glm::dvec3(0, 1, 0));
    config.stage_position_in_world = {1.0, 0.0, 0.0};
    HandSample s = sampleAt(1000, 0.0);
    s.joints[0].position = {1.0, 0.5, -2.0}; // scene: 2 m ahead of the stage origin (stage +x)
    s.joints[0].orientation = config.world_from_stage_rotation;
    BaseFromStage base; // the base is the stage moved 1 m up
    base.pose.position = {0.0f, -1.0f, 0.0f};
    base.flags = 0xF;
    HandHealth health{true, true, false};
    XrHandJointLocationEXT joints[XR_HAND_JOINT_COUNT_EXT];
    XrHandJointLocationsEXT out{XR_TYPE_HAND_JOINT_LOCATIONS_EXT, nullptr, XR_FALSE,
                                XR_HAND_JOINT_COUNT_EXT, joints};
    writeJointLocations(s, health, base, config, out, nullptr);
    EXPECT_EQ(out.isActive, XR_TRUE);
    // stage_from_world turns scene -z (2 m) into stage +x; the base is 1 m below.
    EXPECT_NEAR(joints[0].pose.position.x, 2.0, 1e-6);
    EXPECT_NEAR(joints[0].pose.position.y, -0.5, 1e-6);
    EXPECT_NEAR(joints[0].pose.position.z, 0.0, 1e-6);
    EXPECT_NEAR(joints[0].pose.orientation.w, 1.0, 1e-6); // the stage's own axes
    EXPECT_EQ(joints[XR_HAND_JOINT_PALM_EXT].locationFlags, 0xFu);
    EXPECT_EQ(joints[XR_HAND_JOINT_INDEX_TIP_EXT].locationFlags,
              XR_SPACE_LOCATION_POSITION_VALID_BIT | XR_SPACE_LOCATION_ORIENTATION_VALID_BIT);
    base.flags = 0; // the base space cannot be located: nothing can
    writeJointLocations(s, health, base, config, out, nullptr);
    EXPECT_EQ(out.isActive, XR_FALSE);
    EXPECT_EQ(joints[0].locationFlags, 0u);
}

std::string writeFile(const std::string& name, const std::string& text) {
    const std::string path = std::filesystem::temp_directory_path() / name;
    std::FILE* f = std::fopen(path.c_str(), "w");
    std::fputs(text.c_str(), f);
    std::fclose(f);
    return path;
}

TEST(OpenXrConfig, ReadsEveryKeyAndNamesTheWrongOne) {
    const std::string ok =
        writeFile("handd_xr_ok.toml", "endpoint = \"unix:/tmp/x.sock\"\nmax_frame_age_ms = 80\n"
                                      "tracker_lost_after_ms = 250\n[world_from_stage]\n"
                                      "position = [1, 2, 3]\norientation = [0, 1, 0, 0]\n");
    const LayerConfig c = loadLayerConfig(ok);
    EXPECT_EQ(c.endpoint, "unix:/tmp/x.sock");
    EXPECT_EQ(c.max_frame_age_ns, 80'000'000);
    EXPECT_EQ(c.tracker_lost_after_ns, 250'000'000);
    EXPECT_EQ(c.stage_position_in_world, glm::dvec3(1, 2, 3));
    EXPECT_EQ(c.world_from_stage_rotation, glm::dquat(0, 0, 1, 0));
    EXPECT_EQ(loadLayerConfig("/nonexistent/handd.toml").endpoint, "");
    const auto fails = [](const std::string& text, const std::string& says) {
        const std::string path = writeFile("handd_xr_bad.toml", text);
        try {
            loadLayerConfig(path);
            ADD_FAILURE() << "accepted: " << text;
        } catch (const LayerConfigError& e) {
            EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
        }
    };
    fails("endpont = \"x\"\n", "endpont: unknown key");
    fails("max_frame_age_ms = -1\n", "max_frame_age_ms: expected");
    fails("[world_from_stage]\norientation = [0, 0, 0, 2]\n", "world_from_stage.orientation");
    fails("[world_from_stage]\nposition = [0, 0]\n", "world_from_stage.position");
    fails("endpoint = \n", "handd_xr_bad.toml:1");
    std::filesystem::remove(ok);
}

} // namespace
