// handview's pure parts: the camera's projection, the scene built from a frame, the scene each
// frame belongs to, the subscription it asks for, the overlay's words and boxes, the clock
// offset, the statistics.
#include <cmath>

#include <gtest/gtest.h>

#include "clients/handview/scene/camera_fit.hpp"
#include "clients/handview/scene/font.hpp"
#include "clients/handview/scene/frame_scene.hpp"
#include "clients/handview/scene/overlay.hpp"
#include "clients/handview/stream/clock_offset.hpp"
#include "clients/handview/stream/frame_stats.hpp"
#include "clients/handview/stream/scene_tracker.hpp"
#include "clients/handview/stream/subscription.hpp"
#include "recording/session/session_recording.hpp"

using namespace handd;
using namespace handd::view;

namespace {

struct Recorded {
    v1::Welcome welcome;
    std::vector<v1::Frame> frames;
};

Recorded recorded() {
    recording::SessionRecordingReader reader(HANDD_TEST_DATA "/roll-sphere.hdr");
    Recorded r{reader.welcome(), {}};
    v1::ServerMessage m;
    while (reader.next(m))
        if (m.has_frame())
            r.frames.push_back(m.frame());
    return r;
}

const v1::Frame& touching(const Recorded& r) {
    for (const auto& f : r.frames)
        for (const auto& s : f.sensors())
            if (s.state() == v1::SENSOR_STATE_CONTACT)
                return f;
    throw std::runtime_error("no touching frame in the recording");
}

} // namespace

TEST(ViewCamera, TargetProjectsToTheCentreAndAxesGoWhereTheyShould) {
    OrbitCamera c;
    c.target = {0.1, 0.2, 0.3};
    c.azimuth_deg = 0.0; // eye on +x of the target: world +y is to the right, +z up
    c.elevation_deg = 0.0;
    c.distance = 0.5;
    const Viewport vp{800, 600};
    const auto centre = projectToPixel(c, vp, c.target);
    ASSERT_TRUE(centre);
    EXPECT_NEAR(centre->x, 400.0, 1e-9);
    EXPECT_NEAR(centre->y, 300.0, 1e-9);
    const auto right = projectToPixel(c, vp, c.target + glm::dvec3(0, 0.01, 0));
    const auto up = projectToPixel(c, vp, c.target + glm::dvec3(0, 0, 0.01));
    EXPECT_GT(right->x, 400.0);
    EXPECT_NEAR(right->y, 300.0, 1e-9);
    EXPECT_LT(up->y, 300.0);
    // 1 cm at 0.5 m with a 35° vertical field of view over 600 rows.
    const double ppm = 600.0 / (2.0 * 0.5 * std::tan(glm::radians(17.5)));
    EXPECT_NEAR(pixelsPerMetre(c, vp, c.target), ppm, 1e-6);
    EXPECT_NEAR(right->x - 400.0, 0.01 * ppm, 1e-6);
    EXPECT_FALSE(projectToPixel(c, vp, c.eye() + (c.eye() - c.target)));
}

TEST(ViewCamera, OrbitZoomPanStayBounded) {
    OrbitCamera c;
    c.orbit(10.0, 200.0);
    EXPECT_DOUBLE_EQ(c.elevation_deg, 89.0);
    c.zoom(1e-9);
    EXPECT_DOUBLE_EQ(c.distance, 0.02);
    const glm::dvec3 before = c.target;
    c.pan(0.5, 0.0);
    EXPECT_GT(glm::length(c.target - before), 0.0);
}

TEST(ViewCamera, SpecParsesAndRefusesWhatIsNotAzElDist) {
    const auto s = parseCameraSpec("-30.5,60,0.25");
    EXPECT_DOUBLE_EQ(*s.azimuth_deg, -30.5);
    EXPECT_DOUBLE_EQ(*s.elevation_deg, 60.0);
    EXPECT_DOUBLE_EQ(*s.distance, 0.25);
    EXPECT_THROW(parseCameraSpec("30,60"), std::invalid_argument);
    EXPECT_THROW(parseCameraSpec("30,x,1"), std::invalid_argument);
    EXPECT_THROW(parseCameraSpec("30,60,0"), std::invalid_argument);
    EXPECT_THROW(parseCameraSpec("30,60,1,2"), std::invalid_argument);
    // An elevation is within the poles: [-90, 90] degrees.
    EXPECT_DOUBLE_EQ(*parseCameraSpec("0,90,1").elevation_deg, 90.0);
    EXPECT_DOUBLE_EQ(*parseCameraSpec("0,-90,1").elevation_deg, -90.0);
    EXPECT_THROW(parseCameraSpec("0,100,1"), std::invalid_argument);
    EXPECT_THROW(parseCameraSpec("0,-90.5,1"), std::invalid_argument);
}

TEST(ViewScene, SensorsAtTheirDisplayedCentresColouredByState) {
    const auto r = recorded();
    const auto& f = touching(r);
    const auto scene = buildScene(r.welcome, f, {});
    ASSERT_EQ(scene.sensor_marks.size(), 15u);
    ASSERT_EQ(scene.sensors.size(), 15u);
    int normals = 0;
    for (int i = 0; i < 15; ++i) {
        const auto& s = f.sensors(i);
        const auto& m = scene.sensor_marks[static_cast<std::size_t>(i)];
        EXPECT_EQ(m.index, s.index());
        EXPECT_DOUBLE_EQ(m.centre.x, s.displayed_centre().x());
        EXPECT_DOUBLE_EQ(m.centre.z, s.displayed_centre().z());
        EXPECT_NEAR(m.half_size, 0.8 * r.welcome.hand().sensors(i).radius(), 1e-12);
        const Rgb want = s.state() == v1::SENSOR_STATE_CONTACT      ? kContact
                         : s.state() == v1::SENSOR_STATE_CORRECTION ? kCorrection
                                                                    : kFree;
        EXPECT_EQ(m.colour.g, want.g) << i;
        EXPECT_EQ(m.touching, s.state() != v1::SENSOR_STATE_FREE) << i;
        normals += m.touching ? 1 : 0;
        // The cube's solid is the mark: centred there, half_size along each axis.
        const auto& cube = scene.sensors[static_cast<std::size_t>(i)].world_from_mesh;
        EXPECT_NEAR(glm::length(glm::dvec3(cube[3]) - m.centre), 0.0, 1e-12);
        EXPECT_NEAR(glm::length(glm::dvec3(cube[0])), m.half_size, 1e-9);
    }
    EXPECT_GE(normals, 1);
    EXPECT_EQ(scene.normals.size(), static_cast<std::size_t>(normals));
    SceneOptions no_normals;
    no_normals.normals = false;
    EXPECT_TRUE(buildScene(r.welcome, f, no_normals).normals.empty());
}

TEST(ViewScene, ObjectsFromTheWelcomesShapesAtTheFramesPoses) {
    const auto r = recorded();
    auto f = r.frames.front();
    const auto scene = buildScene(r.welcome, f, {});
    ASSERT_EQ(scene.objects.size(), 1u);
    const auto& ball = r.welcome.scene().objects(0);
    ASSERT_EQ(ball.shape().kind(), v1::SHAPE_KIND_SPHERE);
    const auto& m = scene.objects[0].world_from_mesh;
    EXPECT_NEAR(glm::length(glm::dvec3(m[0])), ball.shape().radius(), 1e-12);
    EXPECT_NEAR(m[3].x, f.objects(0).world_from_object().position().x(), 1e-12);
    EXPECT_TRUE(scene.unknown_objects.empty());
    // An object the Welcome does not know: reported, not drawn.
    auto* extra = f.add_objects();
    extra->set_id(77);
    const auto with_unknown = buildScene(r.welcome, f, {});
    EXPECT_EQ(with_unknown.objects.size(), 1u);
    ASSERT_EQ(with_unknown.unknown_objects.size(), 1u);
    EXPECT_EQ(with_unknown.unknown_objects[0], 77);
}

// A SceneChanged replaces the Welcome's objects for the frames from its first_seq on; an older
// frame that still comes (one the daemon held) keeps the scene before; a new connection starts
// from its own Welcome.
TEST(ViewScene, EachFrameIsDrawnWithTheSceneItBelongsTo) {
    const auto r = recorded();
    SceneTracker tracker;
    EXPECT_EQ(tracker.forFrame(1), nullptr);
    tracker.reset(std::make_shared<const v1::Welcome>(r.welcome));
    v1::SceneChanged change;
    change.set_first_seq(500);
    auto* box = change.mutable_scene()->add_objects();
    box->set_id(31);
    box->mutable_shape()->set_kind(v1::SHAPE_KIND_BOX);
    box->mutable_shape()->mutable_half_extents()->set_x(0.05);
    tracker.changed(change);
    const auto& now = *tracker.forFrame(500);
    ASSERT_EQ(now.scene().objects_size(), 1);
    EXPECT_EQ(now.scene().objects(0).id(), 31);
    EXPECT_EQ(now.hand().sensors_size(), r.welcome.hand().sensors_size()) << "only the scene";
    EXPECT_EQ(tracker.forFrame(499)->scene().objects(0).id(), r.welcome.scene().objects(0).id());
    EXPECT_EQ(tracker.current().get(), &now);
    // Drawn: the frame's object 31 is the box, not an unknown id.
    v1::Frame f = r.frames.front();
    f.set_seq(600);
    f.mutable_objects(0)->set_id(31);
    const auto scene = buildScene(*tracker.forFrame(f.seq()), f, {});
    EXPECT_TRUE(scene.unknown_objects.empty());
    ASSERT_EQ(scene.object_marks.size(), 1u);
    EXPECT_EQ(scene.object_marks[0].shape.kind(), v1::SHAPE_KIND_BOX);
    // A second change: the first one's scene is now the one before.
    change.set_first_seq(900);
    change.mutable_scene()->mutable_objects(0)->set_id(32);
    tracker.changed(change);
    EXPECT_EQ(tracker.forFrame(899)->scene().objects(0).id(), 31);
    EXPECT_EQ(tracker.forFrame(900)->scene().objects(0).id(), 32);
    tracker.reset(std::make_shared<const v1::Welcome>(r.welcome));
    EXPECT_EQ(tracker.forFrame(5000)->scene().objects(0).id(), r.welcome.scene().objects(0).id());
}

TEST(ViewScene, BonesOrJointsAndTheGhost) {
    const auto r = recorded();
    const auto& f = r.frames.front();
    ASSERT_EQ(f.corrected().bones_size(), 20);
    const auto bones = buildScene(r.welcome, f, {});
    // 15 finger segments, 5 wrist-to-knuckle and 3 knuckle capsules.
    EXPECT_EQ(bones.hand_capsules.size(), 23u);
    EXPECT_TRUE(bones.ghost.empty());
    SceneOptions joints;
    joints.style = HandStyle::OpenXrJoints;
    joints.ghost = true;
    const auto xr = buildScene(r.welcome, f, joints);
    // 26 joint spheres and 24 links: every joint but the palm and the wrist has a parent.
    EXPECT_EQ(xr.hand_capsules.size(), 26u + 24u);
    EXPECT_FALSE(xr.ghost.empty());
    // The scene centre lies inside the hand's box.
    EXPECT_LT(glm::length(bones.centre - toVec(f.corrected().bones(6).position())), 0.2);
}

TEST(ViewSubscription, DisplayRateLatestAndOnlyWhatIsDrawn) {
    DisplayWants w;
    w.display_hz = 60.0;
    w.tick_rate_hz = 1000.0;
    auto s = displaySubscription(w);
    EXPECT_EQ(s.delivery(), v1::DELIVERY_LATEST);
    EXPECT_EQ(s.decimation(), 1u); // the daemon decimates by time: exactly 60 frames/s
    EXPECT_DOUBLE_EQ(s.max_rate_hz(), 60.0);
    EXPECT_FALSE(s.no_frames());
    std::set<int> c(s.contents().begin(), s.contents().end());
    EXPECT_EQ(
        c, (std::set<int>{v1::CONTENT_CORRECTED_HAND, v1::CONTENT_SENSORS, v1::CONTENT_OBJECTS}));
    w.ghost = true;
    w.style = HandStyle::OpenXrJoints;
    s = displaySubscription(w);
    c = std::set<int>(s.contents().begin(), s.contents().end());
    EXPECT_TRUE(c.count(v1::CONTENT_MEASURED_HAND));
    EXPECT_TRUE(c.count(v1::CONTENT_OPENXR_JOINTS));
    // A daemon older than minor 2: every Nth tick, never fewer frames than the display's.
    w.daemon_minor = 1;
    s = displaySubscription(w);
    EXPECT_EQ(s.decimation(), 16u); // 62.5 frames/s
    EXPECT_EQ(s.max_rate_hz(), 0.0);
    EXPECT_EQ(displayDecimation(90.0, 1000.0), 11u);
    EXPECT_EQ(displayDecimation(144.0, 100.0), 1u);
    EXPECT_EQ(displayDecimation(0.0, 1000.0), 1u);
    EXPECT_EQ(displayDecimation(60.0, 0.0), 1u);
}

TEST(ViewOverlay, PanelsFitAndSayWhatTheStreamSays) {
    StatusInfo info;
    info.source = "tcp://127.0.0.1:7464";
    info.connection = "daemon gone (connection closed); reconnecting (attempt 2)";
    info.connection_ok = false;
    info.frames_dropped = 3;
    info.objects.push_back({1, "sphere", "SECURE_GRASP"});
    info.devices.push_back({"glove", false, "lost"});
    const auto lines = statusLines(info);
    auto has = [&](const std::string& text) {
        for (const auto& l : lines)
            if (l.text.find(text) != std::string::npos)
                return true;
        return false;
    };
    EXPECT_TRUE(has("reconnecting (attempt 2)"));
    EXPECT_TRUE(has("object 1 sphere: SECURE_GRASP"));
    EXPECT_TRUE(has("glove: LOST"));
    EXPECT_TRUE(has("drops 3"));
    EXPECT_TRUE(has("no Pong yet"));
    const Viewport vp{640, 480};
    const auto panels = layoutOverlay(info, HelpPanel::Full, vp);
    ASSERT_EQ(panels.size(), 2u);
    for (const auto& p : panels) {
        EXPECT_GE(p.x, 0);
        EXPECT_GE(p.y, 0);
        EXPECT_LE(p.x + p.width, vp.width);
        EXPECT_LE(p.y + p.height, vp.height);
    }
    EXPECT_EQ(panels[1].y + panels[1].height, vp.height); // help at the bottom
    EXPECT_EQ(layoutOverlay(info, HelpPanel::None, vp).size(), 1u);
}

TEST(ViewFont, GlyphsAreDrawnAndDistinct) {
    EXPECT_EQ(glyph(' '), Glyph{});
    const Glyph a = glyph('A');
    EXPECT_EQ(a[0], 0b01110);
    EXPECT_EQ(a[3], 0b11111);
    std::set<Glyph> seen;
    for (char c = '!'; c <= '~'; ++c) {
        EXPECT_NE(glyph(c), Glyph{}) << c;
        seen.insert(glyph(c));
    }
    EXPECT_EQ(seen.size(), static_cast<std::size_t>('~' - '!' + 1));
    EXPECT_EQ(glyph('\x7f'), glyph('?'));
}

TEST(ViewClock, OffsetFromTheLeastDelayedRoundTrip) {
    ClockOffset c;
    EXPECT_FALSE(c.offsetNs());
    // Server clock = client + 1000; symmetric 50 ns each way.
    c.add(10'000, 11'050, 10'100);
    EXPECT_EQ(*c.offsetNs(), 1000);
    EXPECT_EQ(*c.rttNs(), 100);
    // A slow, asymmetric round trip does not move the estimate.
    c.add(20'000, 21'020, 25'000);
    EXPECT_EQ(*c.offsetNs(), 1000);
    c.add(30'000, 31'010, 30'020); // faster still: taken
    EXPECT_EQ(*c.offsetNs(), 1000);
    EXPECT_EQ(*c.rttNs(), 20);
}

TEST(ViewStats, ConflationDropsRatesAndDevices) {
    FrameStats s;
    auto frame = [](std::uint64_t seq) {
        v1::Frame f;
        f.set_seq(seq);
        f.set_tick_monotonic_ns(static_cast<std::int64_t>(seq) * 1'000'000);
        f.mutable_glove()->set_valid(true);
        f.mutable_glove()->set_age_ns(2'000'000);
        f.mutable_tracker()->set_valid(true);
        f.mutable_tracker()->set_age_ns(900'000'000);
        return f;
    };
    // Every 16th tick wanted; 32 -> 80 skips two of them.
    for (std::uint64_t seq : {16, 32, 80, 96})
        s.onFrame(frame(seq), static_cast<std::int64_t>(seq) * 1'000'000 + 300'000, 16,
                  std::int64_t{0});
    EXPECT_EQ(s.conflated(), 2u);
    EXPECT_NEAR(s.tickHz(), 1000.0, 1e-6);
    EXPECT_NEAR(s.frameHz(), 3.0 / 0.080, 1e-6);
    EXPECT_NEAR(*s.latencyReceiveMs(), 0.3, 1e-9);
    // A better offset estimate (a faster round trip) restarts the average: what the first,
    // slower pings got wrong (here 2 ms) does not linger.
    s.onFrame(frame(112), 112'000'000 + 300'000, 16, std::int64_t{-2'000'000});
    EXPECT_NEAR(*s.latencyReceiveMs(), -1.7, 1e-9);
    s.onFrame(frame(128), 128'000'000 + 300'000, 16, std::int64_t{0});
    EXPECT_NEAR(*s.latencyReceiveMs(), 0.3, 1e-9);
    v1::Event e;
    e.mutable_frames_dropped()->set_count(5);
    s.onEvent(e);
    EXPECT_EQ(s.dropped(), 5u);
    auto devices = s.devices();
    ASSERT_EQ(devices.size(), 2u);
    EXPECT_TRUE(devices[0].ok);  // glove, 2 ms old
    EXPECT_FALSE(devices[1].ok); // tracker, 900 ms old
    v1::Event lost;
    lost.mutable_device()->set_role(v1::DEVICE_ROLE_GLOVE);
    lost.mutable_device()->set_connected(false);
    lost.mutable_device()->set_spec("sim");
    s.onEvent(lost);
    EXPECT_FALSE(s.devices()[0].ok);
}
