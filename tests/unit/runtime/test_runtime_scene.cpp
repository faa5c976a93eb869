// The runtime tells of each scene change before the first frame of it: a scene loaded live, and
// the same change as a replay of that run repeats it; a refused scene or a parameter is none.
// links: handd_runtime handd_sim handd_recording_input
#include <chrono>
#include <filesystem>
#include <mutex>
#include <optional>
#include <thread>
#include <unistd.h>

#include <gtest/gtest.h>

#include "daemon/runtime/runtime.hpp"
#include "daemon/sim/scenario.hpp"
#include "daemon/sim/sim_devices.hpp"
#include "recording/input/input_recording.hpp"
#include "wire/framing.hpp"
#include "wire/object_mirror.hpp"

using namespace handd;
using namespace std::chrono_literals;

namespace {

// What the loop published, in its order: frames (their seq and object ids) and scene changes.
struct Published {
    std::uint64_t seq = 0; // a frame's; 0 for a scene change
    std::vector<int> ids;  // the scene's objects as the frames' deltas left it, or the new scene's
    v1::ObjectsScope scope = v1::OBJECTS_SCOPE_UNSPECIFIED; // a frame's
    std::optional<v1::SceneChanged> scene;
};

class Log {
public:
    runtime::Publishers publishers() {
        return {[this](std::shared_ptr<const v1::Frame> f) {
                    Published p;
                    p.seq = f->seq();
                    p.scope = f->objects_scope();
                    std::lock_guard lock(m_);
                    objects_.apply(*f);
                    for (std::size_t i = 0; i < objects_.size(); ++i) {
                        v1::ObjectFrame o;
                        objects_.object(i, o);
                        p.ids.push_back(o.id());
                    }
                    entries_.push_back(std::move(p));
                },
                [](const v1::Event& e) {
                    EXPECT_FALSE(e.has_scene_changed()) << "a scene change comes encoded";
                },
                [this](wire::SharedBytes bytes) {
                    // As a client reads it: one delimited ServerMessage.
                    std::uint64_t length = 0;
                    const int n = wire::decodeVarint(*bytes, length);
                    v1::ServerMessage m;
                    ASSERT_GT(n, 0);
                    ASSERT_EQ(length + static_cast<std::uint64_t>(n), bytes->size());
                    ASSERT_TRUE(m.ParseFromArray(bytes->data() + n, static_cast<int>(length)));
                    ASSERT_TRUE(m.has_event() && m.event().has_scene_changed());
                    const v1::Event& e = m.event();
                    Published p;
                    p.scene = e.scene_changed();
                    for (const auto& o : e.scene_changed().scene().objects())
                        p.ids.push_back(o.id());
                    std::lock_guard lock(m_);
                    entries_.push_back(std::move(p));
                }};
    }
    std::vector<Published> entries() {
        std::lock_guard lock(m_);
        return entries_;
    }
    std::size_t frames() {
        std::lock_guard lock(m_);
        return static_cast<std::size_t>(std::count_if(entries_.begin(), entries_.end(),
                                                      [](const Published& p) { return !p.scene; }));
    }

private:
    std::mutex m_;
    std::vector<Published> entries_;
    wire::ObjectMirror objects_; // the frames list the objects that changed
};

bool waitFor(const std::function<bool()>& done) {
    for (int i = 0; i < 1000 && !done(); ++i)
        std::this_thread::sleep_for(5ms);
    return done();
}

v1::Control loadTwo(int first_id, int second_id) {
    v1::Control load;
    for (int id : {first_id, second_id}) {
        auto* o = load.mutable_load_scene()->add_objects();
        o->set_id(id);
        o->mutable_shape()->set_kind(id == first_id ? v1::SHAPE_KIND_SPHERE : v1::SHAPE_KIND_BOX);
        o->mutable_shape()->set_radius(0.03);
        o->mutable_shape()->mutable_half_extents()->set_x(0.02);
        o->mutable_shape()->mutable_half_extents()->set_y(0.02);
        o->mutable_shape()->mutable_half_extents()->set_z(0.02);
        o->mutable_world_from_object()->mutable_position()->set_x(0.5 + id);
        o->mutable_world_from_object()->mutable_orientation()->set_w(1.0);
        o->set_mu_max(0.4);
    }
    return load;
}

runtime::RuntimeConfig config() {
    runtime::RuntimeConfig c;
    c.rate_hz = 500.0;
    c.realtime_priority = 0;
    c.model.hands[0] = model::HandGeometry::defaults();
    return c;
}

// The one scene change among `entries`, to objects 4 and 9: frames before it have the old
// scene's object, those after it the new ones, and the first after it is its first_seq.
void expectOneChangeBeforeItsFrames(const std::vector<Published>& entries) {
    const auto change = std::find_if(entries.begin(), entries.end(),
                                     [](const Published& p) { return p.scene.has_value(); });
    ASSERT_NE(change, entries.end()) << "no SceneChanged";
    EXPECT_EQ(std::count_if(entries.begin(), entries.end(),
                            [](const Published& p) { return p.scene.has_value(); }),
              1);
    EXPECT_EQ(change->ids, (std::vector<int>{4, 9}));
    const v1::Scene& scene = change->scene->scene();
    EXPECT_EQ(scene.objects(0).shape().kind(), v1::SHAPE_KIND_SPHERE);
    EXPECT_EQ(scene.objects(1).shape().kind(), v1::SHAPE_KIND_BOX);
    EXPECT_EQ(scene.objects(1).world_from_object().position().x(), 9.5); // as loaded
    ASSERT_NE(change, entries.begin()) << "frames of the old scene came first";
    ASSERT_NE(change + 1, entries.end()) << "no frame after the change";
    EXPECT_EQ((change + 1)->seq, change->scene->first_seq());
    EXPECT_EQ((change + 1)->scope, v1::OBJECTS_SCOPE_COMPLETE) << "the new scene's first frame";
    for (auto it = entries.begin(); it != change; ++it)
        EXPECT_EQ(it->ids, std::vector<int>{1}) << "frame " << it->seq;
    for (auto it = change + 1; it != entries.end(); ++it)
        EXPECT_EQ(it->ids, (std::vector<int>{4, 9})) << "frame " << it->seq;
}

} // namespace

TEST(RuntimeScene, ALoadedSceneIsToldBeforeItsFirstFrameAndAReplayTellsItAgain) {
    const std::string rec = (std::filesystem::temp_directory_path() /
                             ("handd-scene-" + std::to_string(getpid()) + ".rec"))
                                .string();
    {
        runtime::RuntimeConfig c = config();
        c.scene = sim::makeScenario("still-hand")->scene(); // object 1
        c.record_input = rec;
        runtime::Runtime rt(c, sim::makeGlove("still-hand"), sim::makeTracker("still-hand"));
        Log log;
        rt.setPublishers(log.publishers());
        rt.start();
        ASSERT_TRUE(waitFor([&] { return log.frames() >= 20; }));
        // No scene change: a parameter (even an object's friction), a refused scene.
        v1::Control kt;
        kt.mutable_set_parameter()->set_parameter(v1::PARAMETER_MU_MAX);
        kt.mutable_set_parameter()->set_number(0.9);
        EXPECT_TRUE(rt.control(kt).ok());
        EXPECT_FALSE(rt.control(loadTwo(4, 4)).ok()) << "an id used twice is refused";
        const v1::ControlReply reply = rt.control(loadTwo(4, 9));
        EXPECT_TRUE(reply.ok()) << reply.message();
        const std::size_t at_load = log.frames();
        ASSERT_TRUE(waitFor([&] { return log.frames() >= at_load + 20; }));
        rt.stop();
        expectOneChangeBeforeItsFrames(log.entries());
    }
    // The replay applies the recorded control between the same ticks: the same change, told
    // the same way. The recording's starting scene is the Welcome's, not a change.
    runtime::Runtime replay(config(), recording::loadInputRecording(rec));
    EXPECT_EQ(replay.welcome().scene().objects(0).id(), 1);
    Log log;
    replay.setPublishers(log.publishers());
    replay.start();
    ASSERT_TRUE(waitFor([&] { return replay.finished(); }));
    replay.stop();
    expectOneChangeBeforeItsFrames(log.entries());
    std::filesystem::remove(rec);
}
