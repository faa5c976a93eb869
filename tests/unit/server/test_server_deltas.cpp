// Object deltas served: a minor-8 session's frames list the objects changed since the frame it
// got before (the whole scene first, after a scene change and a SceneRequest), whatever frames
// it skipped; a minor-7 session's list every object. Over real sockets against a publisher of
// frames as the loop makes them, whose scene at every seq the test knows.
// links: handd_server handd_wire
// shards: 2
#include <atomic>
#include <thread>

#include <gtest/gtest.h>

#include "daemon/server/server.hpp"
#include "tests/unit/server/delta_peer.hpp"
#include "tests/unit/server/fake_hooks.hpp"

using namespace handd;
using namespace handd::testing;
using namespace std::chrono_literals;

namespace {

#ifdef HANDD_SANITIZER_SLOWDOWN
constexpr int kSlowdown = HANDD_SANITIZER_SLOWDOWN;
#else
constexpr int kSlowdown = 1;
#endif

// Two scenes: A (40 objects, ids 100 + k) from seq 1, B (25, ids 500 + k) from the seq the
// test sets. Object k changes at the seqs that are multiples of 3k + 2, and at its scene's
// first frame: its ObjectFrame says the seq it last changed at.
struct Script {
    std::atomic<std::uint64_t> scene_b_from{~0ull};

    std::uint64_t sceneStart(std::uint64_t seq) const {
        return seq >= scene_b_from ? scene_b_from.load() : 1;
    }
    int count(std::uint64_t seq) const { return seq >= scene_b_from ? 25 : 40; }
    int idBase(std::uint64_t seq) const { return seq >= scene_b_from ? 500 : 100; }
    v1::ObjectFrame object(std::uint64_t seq, int k) const {
        const std::uint64_t period = 3 * static_cast<std::uint64_t>(k) + 2;
        const std::uint64_t last = std::max(sceneStart(seq), seq / period * period);
        v1::ObjectFrame o;
        o.set_id(idBase(seq) + k);
        o.mutable_world_from_object()->mutable_position()->set_x(static_cast<double>(last));
        o.mutable_world_from_object()->mutable_orientation()->set_w(1);
        o.mutable_linear_increment()->set_z(0.5 * k);
        o.set_grasp(k % 3 == 0 ? v1::GRASP_STATE_GRASPING : v1::GRASP_STATE_FREE_HAND);
        return o;
    }
    std::vector<v1::ObjectFrame> scene(std::uint64_t seq) const {
        std::vector<v1::ObjectFrame> out;
        for (int k = 0; k < count(seq); ++k)
            out.push_back(object(seq, k));
        return out;
    }
    // The frame of `seq` as the loop makes it (messages::buildFrame).
    std::shared_ptr<v1::Frame> frame(std::uint64_t seq) const {
        auto f = std::make_shared<v1::Frame>();
        f->set_seq(seq);
        f->set_tick_monotonic_ns(std::chrono::steady_clock::now().time_since_epoch().count());
        for (int i = 0; i < 15; ++i)
            f->add_sensors()->set_index(i);
        f->mutable_measured()->mutable_joint_angles()->Resize(1000, 0.5); // 8 kB
        const bool first = seq == sceneStart(seq);
        for (int k = 0; k < count(seq); ++k)
            if (first || seq % (3 * static_cast<std::uint64_t>(k) + 2) == 0)
                *f->add_objects() = object(seq, k);
        f->set_objects_scope(first ? v1::OBJECTS_SCOPE_COMPLETE : v1::OBJECTS_SCOPE_CHANGED);
        if (!first)
            f->set_objects_base_seq(seq - 1);
        return f;
    }
};

class DeltasTest : public ::testing::TestWithParam<int> {
protected:
    void SetUp() override {
        server::ServerConfig config;
        config.listen = {wire::Endpoint::tcp("127.0.0.1", 0)};
        config.io_threads = GetParam();
        config.every_frame_queue = 32;
        config.send_buffer_bytes = 64 * 1024;
        config.write_timeout = 2000ms * kSlowdown;
        server_ = std::make_unique<server::Server>(config, minimalHooks());
        server_->start();
        endpoint_ = server_->boundEndpoints()[0].toString();
        publisher_ = std::thread([this] {
            for (std::uint64_t seq = 1; !stop_; ++seq) {
                server_->publish(script_.frame(seq));
                published_ = seq;
                std::this_thread::sleep_for(1ms * kSlowdown);
            }
        });
    }
    void TearDown() override {
        stop_ = true;
        publisher_.join();
        server_->stop();
    }
    // `n` frames of `peer`, each one's scene (as kept from the deltas) checked against the
    // script's at its seq. Returns the frames.
    std::vector<v1::Frame> check(DeltaPeer& peer, int n) {
        std::vector<v1::Frame> out;
        while (static_cast<int>(out.size()) < n) {
            auto f = peer.frame(3000ms * kSlowdown);
            if (!f) {
                ADD_FAILURE() << "no frame after " << out.size();
                break;
            }
            EXPECT_EQ(peer.scene.error, "");
            const std::string diff = sceneDifference(peer.scene.objects, script_.scene(f->seq()));
            EXPECT_EQ(diff, "") << "at seq " << f->seq();
            if (!diff.empty() || !peer.scene.error.empty())
                break;
            out.push_back(*f);
        }
        return out;
    }

    Script script_;
    std::unique_ptr<server::Server> server_;
    std::string endpoint_;
    std::thread publisher_;
    std::atomic<bool> stop_{false};
    std::atomic<std::uint64_t> published_{0};
};

} // namespace

TEST_P(DeltasTest, EveryFrameFirstTheSceneThenWhatChanged) {
    DeltaPeer peer(endpoint_, {});
    ASSERT_TRUE(peer.connected());
    const auto frames = check(peer, 300);
    ASSERT_EQ(frames.size(), 300u);
    EXPECT_EQ(frames[0].objects_scope(), v1::OBJECTS_SCOPE_COMPLETE);
    EXPECT_EQ(frames[0].objects_size(), 40);
    for (std::size_t i = 1; i < frames.size(); ++i) {
        EXPECT_EQ(frames[i].seq(), frames[i - 1].seq() + 1);
        EXPECT_EQ(frames[i].objects_scope(), v1::OBJECTS_SCOPE_CHANGED);
        EXPECT_LT(frames[i].objects_size(), 40);
    }
}

// Loggers that got the frame before share the loop's frame: one encoding a publication for
// all of them, none made from a mirror after their first frames.
TEST_P(DeltasTest, LoggersShareTheLoopsEncoding) {
    std::vector<std::unique_ptr<DeltaPeer>> loggers;
    for (int i = 0; i < 4; ++i)
        loggers.push_back(std::make_unique<DeltaPeer>(endpoint_, DeltaPeer::Options{}));
    for (auto& l : loggers)
        ASSERT_EQ(check(*l, 5).size(), 5u);
    const auto start = server_->stats();
    // Each read on its own thread: a logger left unread would lose frames (then its next
    // frame is made from the mirror, rightly).
    std::vector<std::thread> readers;
    std::vector<std::size_t> got(loggers.size());
    for (std::size_t i = 0; i < loggers.size(); ++i)
        readers.emplace_back([&, i] { got[i] = check(*loggers[i], 200).size(); });
    for (auto& t : readers)
        t.join();
    const auto end = server_->stats();
    for (const auto n : got)
        ASSERT_EQ(n, 200u);
    const auto published = end.frames_published - start.frames_published;
    EXPECT_EQ(end.frames_complete, start.frames_complete) << "no frame from a mirror";
    EXPECT_LE(end.frames_encoded - start.frames_encoded, published + 4)
        << "one encoding a frame for the four";
    for (auto& l : loggers)
        EXPECT_EQ(l->scene.complete, 1);
}

TEST_P(DeltasTest, AMinorSevenSessionGetsEveryObjectEveryFrame) {
    DeltaPeer old(endpoint_, {.minor = 7});
    ASSERT_TRUE(old.connected());
    const auto frames = check(old, 100);
    ASSERT_EQ(frames.size(), 100u);
    for (const auto& f : frames) {
        EXPECT_EQ(f.objects_size(), 40);
        EXPECT_EQ(f.objects_scope(), v1::OBJECTS_SCOPE_COMPLETE);
    }
    EXPECT_EQ(old.scene.changed, 0);
}

TEST_P(DeltasTest, ALatestSessionAtLowRateGetsWhatChangedSinceItsLastFrame) {
    DeltaPeer peer(endpoint_, {.delivery = v1::DELIVERY_LATEST, .max_rate_hz = 25});
    ASSERT_TRUE(peer.connected());
    const auto frames = check(peer, 20);
    ASSERT_EQ(frames.size(), 20u);
    EXPECT_EQ(frames[0].objects_scope(), v1::OBJECTS_SCOPE_COMPLETE);
    int skipped = 0;
    for (std::size_t i = 1; i < frames.size(); ++i) {
        skipped += frames[i].seq() > frames[i - 1].seq() + 1 ? 1 : 0;
        EXPECT_EQ(frames[i].objects_base_seq(), frames[i - 1].seq());
    }
    EXPECT_GE(skipped, 15) << "25 Hz of a 1 kHz stream skips frames";
}

TEST_P(DeltasTest, DecimatedSessionsGetWhatChangedSinceTheirLastFrame) {
    DeltaPeer every(endpoint_, {.decimation = 7});
    DeltaPeer latest(endpoint_, {.delivery = v1::DELIVERY_LATEST, .decimation = 5});
    DeltaPeer objects(endpoint_,
                      {.delivery = v1::DELIVERY_LATEST, .max_rate_hz = 40, .objects_only = true});
    const auto a = check(every, 60);
    const auto b = check(latest, 60);
    const auto c = check(objects, 20);
    ASSERT_EQ(a.size(), 60u);
    ASSERT_EQ(b.size(), 60u);
    ASSERT_EQ(c.size(), 20u);
    for (const auto& f : a)
        EXPECT_EQ(f.seq() % 7, 0u);
    for (const auto& f : b)
        EXPECT_EQ(f.seq() % 5, 0u);
    EXPECT_EQ(c.back().sensors_size(), 0);
}

TEST_P(DeltasTest, ASceneChangeAndASceneRequestGiveTheWholeScene) {
    DeltaPeer every(endpoint_, {});
    DeltaPeer latest(endpoint_, {.delivery = v1::DELIVERY_LATEST, .max_rate_hz = 30});
    ASSERT_EQ(check(every, 50).size(), 50u);
    ASSERT_EQ(check(latest, 3).size(), 3u);
    script_.scene_b_from = published_ + 200;
    for (DeltaPeer* peer : {&every, &latest}) {
        const int before = peer->scene.complete;
        bool seen = false;
        for (int i = 0; i < 2000 && !seen; ++i) {
            const auto f = check(*peer, 1);
            ASSERT_EQ(f.size(), 1u);
            seen = f[0].seq() >= script_.scene_b_from;
            if (seen) {
                EXPECT_EQ(f[0].objects_scope(), v1::OBJECTS_SCOPE_COMPLETE);
                EXPECT_EQ(f[0].objects_size(), 25);
            }
        }
        EXPECT_TRUE(seen);
        EXPECT_EQ(peer->scene.complete, before + 1);
        ASSERT_EQ(check(*peer, 3).size(), 3u);
    }
    // A SceneRequest: one frame with every object, then deltas again.
    const int before = latest.scene.complete;
    latest.sceneRequest();
    const auto after = check(latest, 6);
    ASSERT_EQ(after.size(), 6u);
    EXPECT_EQ(latest.scene.complete, before + 1);
    EXPECT_EQ(after.back().objects_scope(), v1::OBJECTS_SCOPE_CHANGED);
}

TEST_P(DeltasTest, ASceneRequestStormCostsAtMostOneWholeSceneAFrame) {
    DeltaPeer peer(endpoint_, {.delivery = v1::DELIVERY_LATEST, .max_rate_hz = 50});
    ASSERT_EQ(check(peer, 2).size(), 2u);
    const auto start = server_->stats();
    for (int i = 0; i < 5000; ++i)
        peer.sceneRequest();
    const auto frames = check(peer, 20);
    ASSERT_EQ(frames.size(), 20u);
    const auto end = server_->stats();
    EXPECT_GE(end.scene_requests - start.scene_requests, 5000u);
    // One frame with every object for each frame sent at most, however many requests came.
    EXPECT_LE(end.frames_complete - start.frames_complete, 20u + 2u);
    EXPECT_GE(peer.scene.complete, 2);
    // The daemon serves on: a logger that comes now gets the scene, then deltas.
    DeltaPeer logger(endpoint_, {});
    ASSERT_EQ(check(logger, 200).size(), 200u);
    EXPECT_EQ(logger.scene.complete, 1);
}

// Sessions go round robin over the shards: with two, `late` is the first of the second shard,
// whose io thread took no frame before it came. Its mirror catches up from the server's newest
// objects, across the scene change and the thousand frames let go since.
TEST_P(DeltasTest, ASessionOnAShardThatSawNoFrameGetsTheSceneAsItIsNow) {
    DeltaPeer first(endpoint_, {.delivery = v1::DELIVERY_LATEST, .max_rate_hz = 30});
    ASSERT_EQ(check(first, 3).size(), 3u);
    script_.scene_b_from = published_ + 100;
    const std::uint64_t until = script_.scene_b_from + 1000;
    const auto deadline = std::chrono::steady_clock::now() + 60s * kSlowdown;
    while (published_ < until && std::chrono::steady_clock::now() < deadline)
        std::this_thread::sleep_for(10ms);
    ASSERT_GE(published_, until) << "the publisher stood still";
    const auto before = server_->stats();
    DeltaPeer late(endpoint_, {.delivery = v1::DELIVERY_LATEST, .max_rate_hz = 30});
    const auto frames = check(late, 10);
    ASSERT_EQ(frames.size(), 10u);
    EXPECT_GE(frames[0].seq(), until);
    EXPECT_EQ(frames[0].objects_scope(), v1::OBJECTS_SCOPE_COMPLETE);
    EXPECT_EQ(frames[0].objects_size(), 25);
    EXPECT_EQ(frames.back().objects_scope(), v1::OBJECTS_SCOPE_CHANGED);
    if (GetParam() == 2) { // the late one's shard caught up (one shard may have had no need)
        EXPECT_GT(server_->stats().object_resyncs, before.object_resyncs);
    }
    ASSERT_EQ(check(first, 3).size(), 3u);
}

TEST_P(DeltasTest, AnEveryFrameSessionThatLostFramesGoesOnSinceItsLastOne) {
    DeltaPeer peer(endpoint_, {});
    ASSERT_EQ(check(peer, 20).size(), 20u);
    // Not reading while the publisher goes 400 frames on: its queue (32) and the sockets'
    // buffers (about 25 of these 8 kB frames) overflow. Counted in frames published, not in
    // time, since a loaded host publishes fewer than 1 kHz.
    const std::uint64_t from = published_;
    const auto deadline = std::chrono::steady_clock::now() + 30s * kSlowdown;
    while (published_ < from + 400 && std::chrono::steady_clock::now() < deadline)
        std::this_thread::sleep_for(10ms);
    ASSERT_GE(published_, from + 400) << "the publisher stood still";
    const auto frames = check(peer, 400);
    ASSERT_EQ(frames.size(), 400u);
    std::uint64_t gaps = 0;
    for (std::size_t i = 1; i < frames.size(); ++i)
        gaps += frames[i].seq() - frames[i - 1].seq() - 1;
    EXPECT_GT(gaps, 0u) << "the test made no loss";
    EXPECT_GT(peer.dropped, 0u) << "the losses were reported";
}

INSTANTIATE_TEST_SUITE_P(Shards, DeltasTest, ::testing::Values(1, 2),
                         [](const ::testing::TestParamInfo<int>& p) {
                             return std::to_string(p.param) + "shards";
                         });
