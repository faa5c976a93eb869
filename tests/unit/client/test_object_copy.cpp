// ObjectFrames copied in place (the client library's kept scene and the frames it fills): the
// bytes of CopyFrom, and no allocation once the target has its sub-messages.
// links: handd_client
#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "handd/scene.hpp"
#include "tests/unit/client/scene_frames.hpp"
#include "tests/unit/harness/counting_allocator.hpp"

using namespace handd;
using handd::testing::bytesOf;
using handd::testing::changedFrame;
using handd::testing::completeFrame;
using handd::testing::g_allocations;
using handd::testing::objectAt;

namespace {

// Values a copy can get wrong: zeros of both signs (proto3 writes -0.0, not +0.0), NaN,
// infinities, the extremes.
double edgy(std::mt19937& rng) {
    static const double kValues[] = {0.0,
                                     -0.0,
                                     1.0,
                                     -2.5e-300,
                                     std::numeric_limits<double>::quiet_NaN(),
                                     std::numeric_limits<double>::infinity(),
                                     -std::numeric_limits<double>::max(),
                                     std::numeric_limits<double>::denorm_min()};
    std::uniform_int_distribution<int> pick(0, 9);
    const int i = pick(rng);
    return i < 8 ? kValues[i] : std::uniform_real_distribution<double>(-10, 10)(rng);
}

// An ObjectFrame with each sub-message present or not, at random.
v1::ObjectFrame randomObject(std::mt19937& rng) {
    std::bernoulli_distribution present(0.7);
    v1::ObjectFrame o;
    o.set_id(std::uniform_int_distribution<int>(-3, 3)(rng) * 700'000'000);
    const auto vec = [&](v1::Vec3& v) {
        v.set_x(edgy(rng));
        v.set_y(edgy(rng));
        v.set_z(edgy(rng));
    };
    if (present(rng)) {
        auto& p = *o.mutable_world_from_object();
        if (present(rng))
            vec(*p.mutable_position());
        if (present(rng)) {
            auto& q = *p.mutable_orientation();
            q.set_w(edgy(rng));
            q.set_x(edgy(rng));
            q.set_y(edgy(rng));
            q.set_z(edgy(rng));
        }
    }
    if (present(rng))
        vec(*o.mutable_linear_increment());
    if (present(rng))
        vec(*o.mutable_angular_increment());
    o.set_grasp(static_cast<v1::GraspState>(std::uniform_int_distribution<int>(0, 5)(rng)));
    o.set_hand(std::uniform_int_distribution<std::uint32_t>(0, 3)(rng) * 1'500'000'000u);
    return o;
}

} // namespace

// The objects of a CHANGED frame copied into the kept scene's, and the scene's into a frame's
// (which held others): each the same bytes as the object it copies.
TEST(ObjectCopy, GivesTheBytesOfTheObjectCopied) {
    std::mt19937 rng(8);
    client::KeptScene scene;
    v1::Frame frame;
    for (int i = 0; i < 20'000; ++i) {
        v1::ObjectFrame held = randomObject(rng); // whatever the scene's object held
        v1::ObjectFrame from = randomObject(rng);
        from.set_id(held.id());
        scene.apply(completeFrame(2 * i + 1, {held}));
        ASSERT_EQ(scene.apply(changedFrame(2 * i + 2, 2 * i + 1, {from})),
                  client::KeptScene::Update::Applied);
        ASSERT_EQ(bytesOf(scene.objects().Get(0)), bytesOf(from)) << from.DebugString() << "over\n"
                                                                  << held.DebugString();
        if (frame.objects_size() == 0)
            frame.add_objects();
        *frame.mutable_objects(0) = randomObject(rng); // the frame's object held another
        scene.fill(frame);
        ASSERT_EQ(frame.objects_size(), 1);
        ASSERT_EQ(bytesOf(frame.objects(0)), bytesOf(from));
    }
}

// A newer daemon's fields, unknown to this build, on either side: copied as they came, and
// none of the old object's kept.
TEST(ObjectCopy, UnknownFieldsAreCopiedAsTheyCame) {
    std::mt19937 rng(3);
    v1::ObjectFrame plain = randomObject(rng);
    plain.mutable_world_from_object()->mutable_position()->set_x(0.5);
    // Field 15 (varint 7) on the object and, inside its pose's position, field 9 (fixed64).
    v1::ObjectFrame newer;
    ASSERT_TRUE(newer.ParseFromString(plain.SerializeAsString() + std::string("\x78\x07", 2)));
    v1::Vec3 position;
    ASSERT_TRUE(position.ParseFromString(std::string("\x09", 1) + std::string(8, '\x01') +
                                         std::string("\x49", 1) + std::string(8, '\x02')));
    *newer.mutable_world_from_object()->mutable_position() = position;
    ASSERT_NE(bytesOf(newer), bytesOf(plain));
    v1::ObjectFrame bare;
    bare.set_id(plain.id());
    std::uint64_t seq = 1;
    for (const v1::ObjectFrame& held : {plain, newer, bare}) {
        for (const v1::ObjectFrame& from : {plain, newer, bare}) {
            client::KeptScene scene;
            scene.apply(completeFrame(seq, {held}));
            ASSERT_EQ(scene.apply(changedFrame(seq + 1, seq, {from})),
                      client::KeptScene::Update::Applied);
            EXPECT_EQ(bytesOf(scene.objects().Get(0)), bytesOf(from));
            v1::Frame frame = completeFrame(seq + 1, {held});
            scene.fill(frame);
            EXPECT_EQ(bytesOf(frame.objects(0)), bytesOf(from));
            seq += 2;
        }
    }
    // A table that never had an unknown field, filled into a frame whose object has some (a
    // frame it was not given): none of them stays.
    client::KeptScene scene;
    scene.apply(completeFrame(1, {plain}));
    v1::Frame frame = completeFrame(2, {newer});
    scene.fill(frame);
    EXPECT_EQ(bytesOf(frame.objects(0)), bytesOf(plain));
}

// The kept scene's changes and the frames it fills, once they have held the whole scene:
// no allocation (each copy of an object into one that had its sub-messages allocated them
// again, five a object).
TEST(ObjectCopy, AKeptSceneFilledIntoAFrameAgainAllocatesNothing) {
    std::vector<v1::ObjectFrame> objects;
    for (int i = 0; i < 1000; ++i)
        objects.push_back(objectAt(i, 1));
    client::KeptScene scene;
    scene.apply(completeFrame(1, objects));
    v1::Frame frame = changedFrame(2, 1, {objectAt(5, 2)});
    scene.apply(frame);
    scene.fill(frame); // the frame's objects allocated here, once
    ASSERT_EQ(frame.objects_size(), 1000);
    for (std::uint64_t seq = 3; seq < 10; ++seq) {
        // A CHANGED frame's own objects, built before the count.
        const v1::Frame changes =
            changedFrame(seq, seq - 1, {objectAt(7, seq), objectAt(900, seq)});
        const long before = g_allocations.load();
        ASSERT_EQ(scene.apply(changes), client::KeptScene::Update::Applied);
        scene.fill(frame);
        EXPECT_EQ(g_allocations.load() - before, 0) << "seq " << seq;
    }
    objects[5] = objectAt(5, 2);
    objects[7] = objectAt(7, 9);
    objects[900] = objectAt(900, 9);
    EXPECT_EQ(bytesOf(frame), bytesOf(completeFrame(2, objects)));
}
