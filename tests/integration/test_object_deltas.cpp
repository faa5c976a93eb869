// Object deltas from the real daemon: a minor-8 client keeps the scene from its frames (the
// whole scene first, then the objects changed since the frame it got before) and has, at every
// seq, what a minor-7 client is sent at that seq, every object and every field, whether it
// takes every frame or a few a second; a SceneRequest and a scene change give the whole scene;
// a storm of SceneRequests leaves the daemon serving.
#include <atomic>
#include <cstdio>
#include <fstream>
#include <map>
#include <thread>

#include <gtest/gtest.h>

#include "daemon/sim/scenario.hpp"
#include "handd/client.hpp"
#include "tests/integration/daemon_process.hpp"
#include "tests/unit/harness/scene_toml.hpp"
#include "tests/unit/server/delta_peer.hpp"

using namespace handd;
using namespace handd::testing;
using namespace std::chrono_literals;

namespace {

constexpr int kStatic = 30; // objects beside the scenario's, out of the hand's reach

// press-two-boxes' scene (the index pushes both boxes) and kStatic spheres far off.
std::string writeScene(const std::string& dir) {
    std::vector<model::Object> objects = sim::makeScenario("press-two-boxes")->scene();
    for (int i = 0; i < kStatic; ++i) {
        model::Object o;
        o.id = 100 + i;
        o.shape.kind = model::ShapeKind::Sphere;
        o.shape.radius = 0.02;
        o.world_from_object.position = model::Vec3(2.0 + 0.1 * i, 1.0, 0.0);
        objects.push_back(o);
    }
    const std::string path = dir + "/deltas.toml";
    std::ofstream out(path);
    for (const auto& o : objects) {
        handd::testing::writeSceneObject(out, o);
        out << "\n";
    }
    return path;
}

std::vector<std::string> daemonArgs(const std::string& scene) {
    return {"--scene", scene, "--glove", "sim:press-two-boxes", "--tracker", "sim:press-two-boxes"};
}

// A frame without its objects (and their scope): the rest must be the same for every minor.
std::string withoutObjects(v1::Frame f) {
    f.clear_objects();
    f.clear_objects_scope();
    f.clear_objects_base_seq();
    return f.SerializeAsString();
}

// Reads `peer` on its own thread until its frames span `duration` of the daemon's ticks (a
// window of the scenario's time, which the wall clock is not on a loaded host: a daemon that
// starts late or falls behind would shift it): every frame, and, with `scenes`, the scene its
// deltas left after each (by seq; a copy of every object per frame, which a reader that only
// checks the chain need not pay for).
struct Recorded {
    std::vector<v1::Frame> frames;
    std::map<std::uint64_t, std::vector<v1::ObjectFrame>> scenes;
    std::string error;
};

Recorded record(DeltaPeer& peer, std::chrono::milliseconds duration, bool scenes = true) {
    Recorded r;
    const auto give_up = std::chrono::steady_clock::now() + 10 * duration;
    const auto span = std::chrono::nanoseconds(duration).count();
    while (r.frames.empty() ||
           r.frames.back().tick_monotonic_ns() - r.frames.front().tick_monotonic_ns() < span) {
        if (std::chrono::steady_clock::now() > give_up) {
            r.error = "the frames did not span the window in ten times its length";
            break;
        }
        auto f = peer.frame(2000ms);
        if (!f) {
            r.error = peer.goodbye ? "a Goodbye, then no frame within 2 s" : "no frame within 2 s";
            break;
        }
        if (scenes)
            r.scenes[f->seq()] = peer.scene.objects;
        r.frames.push_back(std::move(*f));
    }
    if (r.error.empty())
        r.error = peer.scene.error;
    return r;
}

class ObjectDeltas : public ::testing::Test {
protected:
    ObjectDeltas()
        : scene_dir_(makeDir())
        , daemon_(daemonArgs(writeScene(scene_dir_))) {}
    ~ObjectDeltas() override { std::filesystem::remove_all(scene_dir_); }
    static std::string makeDir() {
        char tmpl[] = "/tmp/handd-deltas-XXXXXX";
        return ::mkdtemp(tmpl);
    }
    // Every frame of `got` checked against the minor-7 client's frame of the same seq: its
    // scene, as kept from the deltas, is the one the old client was sent, object for object,
    // field for field, and the rest of the frame is the same. Returns the seqs compared.
    int compare(const Recorded& got, const Recorded& old) {
        std::map<std::uint64_t, const v1::Frame*> by_seq;
        for (const auto& f : old.frames)
            by_seq[f.seq()] = &f;
        int compared = 0;
        for (const auto& f : got.frames) {
            const auto it = by_seq.find(f.seq());
            if (it == by_seq.end())
                continue;
            const v1::Frame& o = *it->second;
            const std::vector<v1::ObjectFrame> want(o.objects().begin(), o.objects().end());
            const std::string diff = sceneDifference(got.scenes.at(f.seq()), want);
            EXPECT_EQ(diff, "") << "at seq " << f.seq();
            EXPECT_EQ(withoutObjects(f), withoutObjects(o)) << "at seq " << f.seq();
            if (!diff.empty())
                break;
            ++compared;
        }
        return compared;
    }

    std::string scene_dir_;
    DaemonProcess daemon_;
};

} // namespace

TEST_F(ObjectDeltas, EveryFrameAndLowRateLatestKeepWhatAMinorSevenClientIsSent) {
    DeltaPeer every(daemon_.tcp(), {});
    DeltaPeer latest(daemon_.tcp(), {.delivery = v1::DELIVERY_LATEST, .max_rate_hz = 20});
    DeltaPeer old(daemon_.tcp(), {.minor = 7});
    Recorded a, b, c;
    // 3 s of ticks: the boxes are pushed from 0 to 1.5 s of the scenario's 4 s loop, and back,
    // so any such window holds at least 0.5 s of the push.
    std::thread ta([&] { a = record(every, 3000ms); });
    std::thread tb([&] { b = record(latest, 3000ms); });
    c = record(old, 3200ms, false); // compared with a's and b's scenes, its own frames
    ta.join();
    tb.join();
    // The daemon's log says why a session ended (a reader that lost frames for 10 s is a slow
    // consumer, one that read nothing for 2 s a write timeout).
    ASSERT_EQ(a.error, "") << daemon_.log();
    ASSERT_EQ(b.error, "") << daemon_.log();
    ASSERT_EQ(c.error, "") << daemon_.log();
    const int objects = kStatic + 2;
    for (const auto& f : c.frames)
        ASSERT_EQ(f.objects_size(), objects) << "minor 7: every object, every frame";
    EXPECT_EQ(c.frames.front().objects_scope(), v1::OBJECTS_SCOPE_COMPLETE);

    // 3 s at 1 kHz, fewer on a loaded host (a live loop skips the ticks it missed: 886 once
    // under ASan with CTest at two tests per core).
    ASSERT_GT(a.frames.size(), 500u);
    EXPECT_EQ(a.frames.front().objects_scope(), v1::OBJECTS_SCOPE_COMPLETE);
    EXPECT_EQ(a.frames.front().objects_size(), objects);
    int moved_two = 0;
    for (std::size_t i = 1; i < a.frames.size(); ++i) {
        const v1::Frame& f = a.frames[i];
        EXPECT_EQ(f.objects_scope(), v1::OBJECTS_SCOPE_CHANGED) << "seq " << f.seq();
        EXPECT_EQ(f.objects_base_seq(), a.frames[i - 1].seq());
        EXPECT_LE(f.objects_size(), 2) << "the static spheres never change";
        moved_two += f.objects_size() == 2 ? 1 : 0;
    }
    // How many depends on where in the scenario's loop the 3 s fell, later on a slow host.
    EXPECT_GT(moved_two, 10) << "the index pushes both boxes at once";
    // Every seq both have (the minor-7 client, reading every object of every frame, may lose
    // many on a busy host, a sanitizer's build, and still be compared at hundreds).
    EXPECT_GT(compare(a, c), static_cast<int>(a.frames.size()) / 8);

    ASSERT_GE(b.frames.size(), 40u);
    EXPECT_LE(b.frames.size(), 70u);
    EXPECT_EQ(b.frames.front().objects_scope(), v1::OBJECTS_SCOPE_COMPLETE);
    for (std::size_t i = 1; i < b.frames.size(); ++i) {
        EXPECT_GT(b.frames[i].seq(), b.frames[i - 1].seq() + 1) << "20 Hz skips frames";
        EXPECT_EQ(b.frames[i].objects_scope(), v1::OBJECTS_SCOPE_CHANGED);
        EXPECT_EQ(b.frames[i].objects_base_seq(), b.frames[i - 1].seq());
    }
    EXPECT_GT(compare(b, c), static_cast<int>(b.frames.size()) / 8);
}

TEST_F(ObjectDeltas, ASceneRequestAndASceneChangeGiveTheWholeScene) {
    DeltaPeer peer(daemon_.tcp(), {.delivery = v1::DELIVERY_LATEST, .max_rate_hz = 30});
    ASSERT_TRUE(peer.frame(2000ms));
    ASSERT_TRUE(peer.frame(2000ms));
    ASSERT_EQ(peer.scene.complete, 1);
    peer.sceneRequest();
    bool whole = false;
    for (int i = 0; i < 5 && !whole; ++i) {
        const auto f = peer.frame(2000ms);
        ASSERT_TRUE(f);
        whole = f->objects_scope() == v1::OBJECTS_SCOPE_COMPLETE;
        if (whole) {
            EXPECT_EQ(f->objects_size(), kStatic + 2);
        }
    }
    EXPECT_TRUE(whole) << "no frame with every object after the SceneRequest";
    ASSERT_TRUE(peer.frame(2000ms));
    EXPECT_EQ(peer.scene.complete, 2);

    client::Client control;
    client::Options no_frames;
    no_frames.subscription.set_no_frames(true);
    control.connect(daemon_.unix(), no_frames); // the daemon's uid: authorised
    v1::Control load;
    for (int id : {41, 42, 43}) {
        auto* o = load.mutable_load_scene()->add_objects();
        o->set_id(id);
        o->mutable_shape()->set_kind(v1::SHAPE_KIND_SPHERE);
        o->mutable_shape()->set_radius(0.01);
        o->mutable_world_from_object()->mutable_position()->set_x(3.0 + id);
        o->mutable_world_from_object()->mutable_orientation()->set_w(1.0);
    }
    ASSERT_TRUE(control.control(load).ok());
    bool changed = false;
    for (int i = 0; i < 100 && !changed; ++i) {
        const auto f = peer.frame(2000ms);
        ASSERT_TRUE(f);
        changed = f->objects_size() == 3 && f->objects(0).id() == 41;
        if (changed) {
            EXPECT_EQ(f->objects_scope(), v1::OBJECTS_SCOPE_COMPLETE);
        }
    }
    EXPECT_TRUE(changed);
    EXPECT_EQ(peer.scene.error, "");
}

TEST_F(ObjectDeltas, ASceneRequestStormLeavesTheDaemonServing) {
    DeltaPeer storm(daemon_.tcp(), {.delivery = v1::DELIVERY_LATEST, .max_rate_hz = 60});
    DeltaPeer logger(daemon_.tcp(), {});
    ASSERT_TRUE(storm.frame(2000ms));
    std::atomic<bool> stop{false};
    int storm_frames = 0;
    std::thread stormer([&] {
        while (!stop) {
            for (int i = 0; i < 200; ++i)
                storm.sceneRequest();
            storm_frames += storm.frame(20ms) ? 1 : 0;
        }
    });
    const Recorded logged = record(logger, 2000ms, false);
    stop = true;
    stormer.join();
    EXPECT_EQ(logged.error, "") << daemon_.log();
    // Kept up beside the storm: the ticks' frames in order, each a delta on the one before, and
    // a few hundred of them (a daemon stalled by the storm sends a handful; 2000 at 1 kHz).
    EXPECT_GT(logged.frames.size(), 300u) << "the logger kept up beside the storm";
    std::uint64_t gaps = 0;
    for (std::size_t i = 1; i < logged.frames.size(); ++i) {
        ASSERT_GT(logged.frames[i].seq(), logged.frames[i - 1].seq());
        gaps += logged.frames[i].seq() - logged.frames[i - 1].seq() - 1;
        ASSERT_EQ(logged.frames[i].objects_base_seq(), logged.frames[i - 1].seq());
    }
    EXPECT_LE(gaps, logger.dropped) << "a frame lost without a FramesDropped";
    // How many the logger lost is not the daemon's to keep: this reader (some 0.3 ms of CPU a
    // frame of 6 KB under ASan, at normal priority) lags seconds behind the daemon's real-time
    // threads when other tests or CPU hogs take its share, and its session's queue (4 MiB)
    // then loses frames, storm or none (up to 250 of 2000 without one, beside two `yes`). What
    // the storm must not do is hold up the daemon's fan-out: an io thread that falls a second
    // behind the loop drops frames for every session before they reach any queue, and logs so
    // (Shard::drain, daemon/server/shard.cpp).
    EXPECT_EQ(daemon_.log().find("frames behind"), std::string::npos) << daemon_.log();
    EXPECT_EQ(logger.scene.complete, 1) << "the storm's whole scenes are the stormer's only";
    EXPECT_GE(storm_frames, 60);
    EXPECT_GE(storm.scene.complete, storm.scene.changed) << "mostly whole scenes, as asked";
    EXPECT_EQ(storm.scene.error, "");
    // And still serving: a new client gets its scene.
    DeltaPeer later(daemon_.tcp(), {});
    const auto f = later.frame(2000ms);
    ASSERT_TRUE(f);
    EXPECT_EQ(f->objects_scope(), v1::OBJECTS_SCOPE_COMPLETE);
}
