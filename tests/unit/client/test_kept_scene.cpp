// KeptScene on hand-built frames: COMPLETE replaces, CHANGED applies on its base only, a missed
// base loses track until the next COMPLETE, and a long run of skipped frames ends exact.
// links: handd_client
// shards: 2
#include <map>
#include <random>

#include <gtest/gtest.h>

#include "handd/scene.hpp"
#include "tests/unit/client/scene_frames.hpp"

using namespace handd;
using handd::testing::bytesOf;
using handd::testing::changedFrame;
using handd::testing::completeFrame;
using handd::testing::objectAt;
using Update = client::KeptScene::Update;

namespace {

std::vector<std::int32_t> idsOf(const client::KeptScene& s) {
    std::vector<std::int32_t> ids;
    for (const auto& o : s.objects())
        ids.push_back(o.id());
    return ids;
}

} // namespace

TEST(KeptScene, ACompleteFrameIsTheWholeSceneInItsOrder) {
    client::KeptScene s;
    EXPECT_FALSE(s.current());
    EXPECT_EQ(s.apply(completeFrame(10, {objectAt(7, 1), objectAt(3, 1), objectAt(5, 1)})),
              Update::Replaced);
    EXPECT_TRUE(s.current());
    EXPECT_EQ(s.seq(), 10u);
    EXPECT_EQ(idsOf(s), (std::vector<std::int32_t>{7, 3, 5}));
    ASSERT_NE(s.find(3), nullptr);
    EXPECT_EQ(bytesOf(*s.find(3)), bytesOf(objectAt(3, 1)));
    EXPECT_EQ(s.find(4), nullptr);
}

TEST(KeptScene, AChangedFrameUpdatesOnlyWhatItLists) {
    client::KeptScene s;
    s.apply(completeFrame(10, {objectAt(7, 1), objectAt(3, 1), objectAt(5, 1)}));
    EXPECT_EQ(s.apply(changedFrame(11, 10, {objectAt(5, 2)})), Update::Applied);
    EXPECT_EQ(s.seq(), 11u);
    EXPECT_TRUE(s.current());
    EXPECT_EQ(idsOf(s), (std::vector<std::int32_t>{7, 3, 5}));
    EXPECT_EQ(bytesOf(s.objects().Get(0)), bytesOf(objectAt(7, 1)));
    EXPECT_EQ(bytesOf(s.objects().Get(1)), bytesOf(objectAt(3, 1)));
    EXPECT_EQ(bytesOf(s.objects().Get(2)), bytesOf(objectAt(5, 2)));
    // Nothing changed: still a frame of the chain, the base of the next.
    EXPECT_EQ(s.apply(changedFrame(14, 11, {})), Update::Applied);
    EXPECT_EQ(s.apply(changedFrame(15, 14, {objectAt(7, 3)})), Update::Applied);
    EXPECT_EQ(bytesOf(s.objects().Get(0)), bytesOf(objectAt(7, 3)));
    EXPECT_EQ(bytesOf(s.objects().Get(2)), bytesOf(objectAt(5, 2)));
}

TEST(KeptScene, AGapInTheBaseLosesTrackUntilTheNextCompleteFrame) {
    client::KeptScene s;
    s.apply(completeFrame(10, {objectAt(1, 1), objectAt(2, 1)}));
    // Based on frame 11, which never came: its changes since 11 are not all the changes.
    EXPECT_EQ(s.apply(changedFrame(12, 11, {objectAt(1, 5)})), Update::Lost);
    EXPECT_FALSE(s.current());
    EXPECT_EQ(s.seq(), 10u);
    EXPECT_EQ(bytesOf(s.objects().Get(0)), bytesOf(objectAt(1, 1))); // not applied
    // Even one on the lost frame's seq is not applied: the table is not as of 12.
    EXPECT_EQ(s.apply(changedFrame(13, 12, {objectAt(2, 6)})), Update::Waiting);
    EXPECT_EQ(s.apply(changedFrame(14, 10, {objectAt(2, 6)})), Update::Waiting);
    EXPECT_EQ(bytesOf(s.objects().Get(1)), bytesOf(objectAt(2, 1)));
    EXPECT_EQ(s.apply(completeFrame(15, {objectAt(1, 7), objectAt(2, 7)})), Update::Replaced);
    EXPECT_TRUE(s.current());
    EXPECT_EQ(s.apply(changedFrame(16, 15, {objectAt(2, 8)})), Update::Applied);
    EXPECT_EQ(bytesOf(s.objects().Get(1)), bytesOf(objectAt(2, 8)));
}

TEST(KeptScene, AChangeBeforeAnyCompleteFrameWaits) {
    client::KeptScene s;
    EXPECT_EQ(s.apply(changedFrame(3, 2, {objectAt(1, 1)})), Update::Waiting);
    EXPECT_TRUE(s.objects().empty());
    EXPECT_FALSE(s.current());
}

TEST(KeptScene, ASceneChangeWithFewerObjectsDropsTheOthers) {
    client::KeptScene s;
    s.apply(completeFrame(1, {objectAt(1, 1), objectAt(2, 1), objectAt(3, 1)}));
    EXPECT_EQ(s.apply(completeFrame(2, {objectAt(9, 1)})), Update::Replaced);
    EXPECT_EQ(idsOf(s), (std::vector<std::int32_t>{9}));
    EXPECT_EQ(s.find(2), nullptr);
    // A change to an object the scene no longer has: the stream and the table disagree.
    EXPECT_EQ(s.apply(changedFrame(3, 2, {objectAt(9, 2), objectAt(2, 2)})), Update::Lost);
    EXPECT_FALSE(s.current());
    EXPECT_EQ(bytesOf(s.objects().Get(0)), bytesOf(objectAt(9, 1))); // all or nothing
    // An empty scene is a scene too.
    EXPECT_EQ(s.apply(completeFrame(4, {})), Update::Replaced);
    EXPECT_TRUE(s.current());
    EXPECT_TRUE(s.objects().empty());
}

TEST(KeptScene, IdsReusedByTheNextSceneNameItsObjects) {
    client::KeptScene s;
    s.apply(completeFrame(1, {objectAt(1, 1), objectAt(2, 1), objectAt(3, 1)}));
    // The same ids in another order: positions follow the new scene, not the old one.
    s.apply(completeFrame(2, {objectAt(3, 4), objectAt(1, 4)}));
    EXPECT_EQ(s.apply(changedFrame(3, 2, {objectAt(1, 5)})), Update::Applied);
    EXPECT_EQ(idsOf(s), (std::vector<std::int32_t>{3, 1}));
    EXPECT_EQ(bytesOf(s.objects().Get(0)), bytesOf(objectAt(3, 4)));
    EXPECT_EQ(bytesOf(s.objects().Get(1)), bytesOf(objectAt(1, 5)));
    EXPECT_EQ(bytesOf(*s.find(1)), bytesOf(objectAt(1, 5)));
}

TEST(KeptScene, FramesOfADaemonBeforeMinor8AreComplete) {
    client::KeptScene s;
    EXPECT_EQ(s.apply(completeFrame(1, {objectAt(1, 1)}, v1::OBJECTS_SCOPE_UNSPECIFIED)),
              Update::Replaced);
    EXPECT_EQ(s.apply(completeFrame(5, {objectAt(2, 1)}, v1::OBJECTS_SCOPE_UNSPECIFIED)),
              Update::Replaced);
    EXPECT_EQ(idsOf(s), (std::vector<std::int32_t>{2}));
    EXPECT_TRUE(s.current());
}

TEST(KeptScene, FillPutsEveryObjectIntoAChangedFrame) {
    client::KeptScene s;
    s.apply(completeFrame(1, {objectAt(4, 1), objectAt(2, 1), objectAt(6, 1)}));
    v1::Frame f = changedFrame(2, 1, {objectAt(6, 2)});
    s.apply(f);
    s.fill(f);
    EXPECT_EQ(f.objects_scope(), v1::OBJECTS_SCOPE_COMPLETE);
    EXPECT_EQ(f.objects_base_seq(), 0u);
    EXPECT_EQ(bytesOf(f),
              bytesOf(completeFrame(2, {objectAt(4, 1), objectAt(2, 1), objectAt(6, 2)})));
    // A frame that held more objects (a larger scene before) keeps only the scene's.
    s.apply(completeFrame(3, {objectAt(8, 1)}));
    s.fill(f);
    ASSERT_EQ(f.objects_size(), 1);
    EXPECT_EQ(bytesOf(f.objects(0)), bytesOf(objectAt(8, 1)));
    // Not current: the last poses known, and the frame says it is no COMPLETE one.
    v1::Frame lost = changedFrame(9, 7, {objectAt(8, 9)});
    s.apply(lost);
    s.fill(lost);
    EXPECT_EQ(lost.objects_scope(), v1::OBJECTS_SCOPE_CHANGED);
    ASSERT_EQ(lost.objects_size(), 1);
    EXPECT_EQ(bytesOf(lost.objects(0)), bytesOf(objectAt(8, 1)));
}

// What the issue asks: after a long run in which the reader skips frames (a LATEST session
// the daemon sends only some ticks), the table equals the daemon's scene bit for bit. The
// "daemon" here is the protocol's rule: each frame sent lists the objects that differ from
// what they were in the frame this session was sent before; scene changes are COMPLETE.
TEST(KeptScene, ALongRunOfSkippedFramesEndsWithTheDaemonsScene) {
    std::mt19937 rng(23);
    std::map<std::int32_t, v1::ObjectFrame> truth; // by id
    std::vector<std::int32_t> order;               // scene order
    std::map<std::int32_t, std::string> sent;      // as of the last frame sent
    auto newScene = [&](int n, int first_id) {
        truth.clear();
        order.clear();
        for (int i = 0; i < n; ++i) {
            const std::int32_t id =
                first_id + static_cast<std::int32_t>(rng() % 3 == 0 ? i : 2 * i);
            if (truth.count(id))
                continue;
            truth[id] = objectAt(id, 0);
            order.push_back(id);
        }
    };
    newScene(200, 0);
    client::KeptScene s;
    std::uint64_t last_sent = 0;
    bool scene_changed = true;
    int applied = 0, skipped_ticks = 0;
    for (std::uint64_t seq = 1; seq <= 20000; ++seq) {
        if (seq % 5000 == 0) { // a new scene, ids partly reused, fewer or more objects
            newScene(100 + static_cast<int>(rng() % 200), static_cast<int>(rng() % 50));
            scene_changed = true;
        }
        // A few objects move each tick, most of them rest.
        for (int k = 0; k < 3; ++k) {
            const std::int32_t id = order[rng() % order.size()];
            truth[id] = objectAt(id, static_cast<double>(seq) + 0.25 * k);
        }
        if (rng() % 7 != 0 && !scene_changed) { // this tick is not sent to the session
            ++skipped_ticks;
            continue;
        }
        v1::Frame f;
        if (scene_changed) {
            std::vector<v1::ObjectFrame> all;
            for (auto id : order)
                all.push_back(truth[id]);
            f = completeFrame(seq, all);
            sent.clear();
        } else {
            std::vector<v1::ObjectFrame> changed;
            for (auto id : order)
                if (sent[id] != bytesOf(truth[id]))
                    changed.push_back(truth[id]);
            f = changedFrame(seq, last_sent, changed);
        }
        for (auto id : order)
            sent[id] = bytesOf(truth[id]);
        scene_changed = false;
        last_sent = seq;
        const auto u = s.apply(f);
        ASSERT_TRUE(u == Update::Replaced || u == Update::Applied) << "seq " << seq;
        ++applied;
    }
    EXPECT_GT(skipped_ticks, 10000);
    EXPECT_TRUE(s.current());
    EXPECT_EQ(s.seq(), last_sent);
    ASSERT_EQ(static_cast<std::size_t>(s.objects().size()), order.size());
    for (int i = 0; i < s.objects().size(); ++i)
        EXPECT_EQ(bytesOf(s.objects().Get(i)), bytesOf(truth[order[static_cast<std::size_t>(i)]]))
            << "object " << order[static_cast<std::size_t>(i)];
    EXPECT_GT(applied, 2000);
}
