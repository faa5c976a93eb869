// ObjectMirror alone: a scene replaced by a COMPLETE frame, changes applied by id, the objects
// changed since a frame written out, and catching up with a mirror further on.
// links: handd_wire
#include <memory>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "wire/object_mirror.hpp"

using namespace handd;

namespace {

v1::ObjectFrame object(int id, double x) {
    v1::ObjectFrame o;
    o.set_id(id);
    o.mutable_world_from_object()->mutable_position()->set_x(x);
    return o;
}

v1::Frame complete(std::uint64_t seq, const std::vector<std::pair<int, double>>& objects) {
    v1::Frame f;
    f.set_seq(seq);
    f.set_objects_scope(v1::OBJECTS_SCOPE_COMPLETE);
    for (const auto& [id, x] : objects)
        *f.add_objects() = object(id, x);
    return f;
}

v1::Frame changed(std::uint64_t seq, const std::vector<std::pair<int, double>>& objects) {
    v1::Frame f = complete(seq, objects);
    f.set_objects_scope(v1::OBJECTS_SCOPE_CHANGED);
    f.set_objects_base_seq(seq - 1);
    return f;
}

// What appendObjects wrote, parsed as a Frame's objects: (id, x) in order.
std::vector<std::pair<int, double>> written(const wire::ObjectMirror& m, std::uint64_t base) {
    std::string bytes;
    const std::size_t n = m.appendObjects(base, bytes);
    EXPECT_EQ(bytes.size(), m.objectsBytes(base));
    v1::Frame f;
    EXPECT_TRUE(f.ParseFromString(bytes));
    EXPECT_EQ(static_cast<std::size_t>(f.objects_size()), n);
    std::vector<std::pair<int, double>> out;
    for (const auto& o : f.objects())
        out.emplace_back(o.id(), o.world_from_object().position().x());
    return out;
}

using Objects = std::vector<std::pair<int, double>>;

} // namespace

TEST(ObjectMirror, CompleteReplacesTheSceneInItsOrder) {
    wire::ObjectMirror m;
    m.apply(complete(1, {{30, 1.0}, {10, 2.0}, {20, 3.0}}));
    EXPECT_EQ(m.seq(), 1u);
    EXPECT_EQ(m.sceneSeq(), 1u);
    EXPECT_EQ(written(m, 0), (Objects{{30, 1.0}, {10, 2.0}, {20, 3.0}}));
    m.apply(complete(2, {{5, 9.0}}));
    EXPECT_EQ(written(m, 0), (Objects{{5, 9.0}}));
    EXPECT_EQ(m.sceneSeq(), 2u);
}

TEST(ObjectMirror, UnspecifiedScopeIsEveryObject) {
    wire::ObjectMirror m;
    m.apply(complete(1, {{1, 1.0}, {2, 2.0}}));
    v1::Frame old = complete(2, {{3, 3.0}});
    old.clear_objects_scope(); // a frame of a daemon before minor 8
    m.apply(old);
    EXPECT_EQ(written(m, 0), (Objects{{3, 3.0}}));
}

TEST(ObjectMirror, ChangedUpdatesByIdAndListsWhatChangedSinceABase) {
    wire::ObjectMirror m;
    m.apply(complete(1, {{30, 1.0}, {10, 2.0}, {20, 3.0}}));
    m.apply(changed(2, {{10, 2.5}}));
    m.apply(changed(3, {{20, 3.5}}));
    m.apply(changed(4, {}));
    EXPECT_EQ(m.seq(), 4u);
    EXPECT_EQ(written(m, 0), (Objects{{30, 1.0}, {10, 2.5}, {20, 3.5}}));
    EXPECT_EQ(written(m, 1), (Objects{{10, 2.5}, {20, 3.5}})); // scene order, not change order
    EXPECT_EQ(written(m, 2), (Objects{{20, 3.5}}));
    EXPECT_EQ(written(m, 3), Objects{});
    EXPECT_EQ(m.changedSeq(0), 1u);
    EXPECT_EQ(m.changedSeq(1), 2u);
    EXPECT_EQ(m.changedSeq(2), 3u);
}

TEST(ObjectMirror, ABaseBeforeTheSceneWasReplacedListsEveryObject) {
    wire::ObjectMirror m;
    m.apply(complete(1, {{1, 1.0}, {2, 2.0}}));
    m.apply(complete(5, {{7, 7.0}, {8, 8.0}}));
    m.apply(changed(6, {{8, 8.5}}));
    EXPECT_EQ(written(m, 3), (Objects{{7, 7.0}, {8, 8.5}}));
    EXPECT_EQ(written(m, 5), (Objects{{8, 8.5}}));
}

TEST(ObjectMirror, AnUnknownIdIsCountedAndChangesNothing) {
    wire::ObjectMirror m;
    m.apply(complete(1, {{1, 1.0}}));
    m.apply(changed(2, {{99, 5.0}, {1, 1.5}}));
    EXPECT_EQ(m.unknownIds(), 1u);
    EXPECT_EQ(written(m, 0), (Objects{{1, 1.5}}));
}

TEST(ObjectMirror, CatchUpTakesWhatChangedSince) {
    wire::ObjectMirror behind, ahead;
    for (auto* m : {&behind, &ahead})
        m->apply(complete(1, {{1, 1.0}, {2, 2.0}, {3, 3.0}}));
    behind.apply(changed(2, {{1, 1.2}}));
    ahead.apply(changed(2, {{1, 1.2}}));
    ahead.apply(changed(3, {{2, 2.3}}));
    ahead.apply(changed(4, {{3, 3.4}}));
    behind.catchUp(ahead);
    EXPECT_EQ(behind.seq(), 4u);
    EXPECT_EQ(written(behind, 0), (Objects{{1, 1.2}, {2, 2.3}, {3, 3.4}}));
    EXPECT_EQ(written(behind, 2), (Objects{{2, 2.3}, {3, 3.4}}));
    // The scene replaced meanwhile: all of it.
    ahead.apply(complete(5, {{9, 9.0}}));
    ahead.apply(changed(6, {{9, 9.6}}));
    behind.catchUp(ahead);
    EXPECT_EQ(written(behind, 0), (Objects{{9, 9.6}}));
    EXPECT_EQ(behind.sceneSeq(), 5u);
    EXPECT_EQ(written(behind, 4), (Objects{{9, 9.6}}));
}

namespace {

// Everything a reader of a mirror can see, as bytes: its figures, the objects written out
// since each base, and each object parsed.
std::string view(const wire::ObjectMirror& m, std::uint64_t newest) {
    std::string out = std::to_string(m.seq()) + "/" + std::to_string(m.sceneSeq()) + "/" +
                      std::to_string(m.size()) + "/" + std::to_string(m.unknownIds()) + "|";
    for (std::uint64_t base : {std::uint64_t{0}, newest / 2, newest - 1, newest}) {
        const std::size_t n = m.appendObjects(base, out);
        out += "#" + std::to_string(n) + "#" + std::to_string(m.objectsBytes(base)) + "|";
    }
    for (std::size_t i = 0; i < m.size(); ++i) {
        v1::ObjectFrame o;
        EXPECT_TRUE(m.object(i, o));
        out += o.SerializeAsString() + std::to_string(m.changedSeq(i)) + ";";
    }
    return out;
}

} // namespace

// The server's mirror of the newest frame holds a new scene's frame instead of encoding it
// (applyHeld), and a mirror caught up from it holds the same until encodeHeld(): over random
// streams (scenes in any id order, changes with unknown ids, catch-ups at random), every reader
// of either sees what the mirrors that encode at once show, byte for byte. Each frame is
// referenced by the held mirror alone once applied, so a held object outliving its frame is a
// use after free (the ASan build).
TEST(ObjectMirror, AHeldSceneReadsAsTheEncodedOne) {
    std::mt19937 rng(23);
    auto uniform = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
    wire::ObjectMirror eager, held, eager_behind, held_behind;
    bool behind = true;
    std::vector<int> ids;
    for (std::uint64_t seq = 1; seq <= 3000; ++seq) {
        auto frame = std::make_shared<v1::Frame>();
        frame->set_seq(seq);
        if (seq == 1 || uniform(0, 60) == 0) {
            ids.clear();
            const int n = uniform(0, 40);
            for (int k = 0; k < n; ++k)
                ids.push_back(uniform(0, 3) == 0 ? 1000 - 7 * k : 10 * k + 1); // not all sorted
            frame->set_objects_scope(uniform(0, 4) == 0 ? v1::OBJECTS_SCOPE_UNSPECIFIED
                                                        : v1::OBJECTS_SCOPE_COMPLETE);
            for (int id : ids) {
                v1::ObjectFrame* o = frame->add_objects();
                *o = object(id, uniform(-1000, 1000) * 0.25);
                if (uniform(0, 2) == 0)
                    o->mutable_linear_increment()->set_z(-0.0); // present, all zero
                o->set_grasp(static_cast<v1::GraspState>(uniform(0, 3)));
            }
        } else {
            frame->set_objects_scope(v1::OBJECTS_SCOPE_CHANGED);
            frame->set_objects_base_seq(seq - 1);
            const int n = uniform(0, 4);
            for (int k = 0; k < n && !ids.empty(); ++k)
                *frame->add_objects() =
                    object(uniform(0, 9) == 0 ? 77777
                                              : ids[static_cast<std::size_t>(
                                                    uniform(0, static_cast<int>(ids.size()) - 1))],
                           static_cast<double>(seq) + k);
        }
        eager.apply(*frame);
        held.applyHeld(frame);
        ASSERT_EQ(view(held, seq), view(eager, seq)) << "at seq " << seq;
        // The mirrors behind take some frames as an io thread does: after frames let go, a
        // catch-up first (to the newest, this frame), then the frame itself.
        if (uniform(0, 2) == 0) {
            if (behind) {
                eager_behind.catchUp(eager);
                held_behind.catchUp(held);
                if (uniform(0, 1) == 0)
                    held_behind.encodeHeld();
                ASSERT_EQ(view(held_behind, seq), view(eager_behind, seq)) << "caught up " << seq;
                behind = false;
            }
            eager_behind.apply(*frame);
            held_behind.apply(*frame);
            ASSERT_EQ(view(held_behind, seq), view(eager_behind, seq)) << "took " << seq;
        } else {
            behind = true;
        }
        frame.reset();
    }
    held_behind.encodeHeld();
    EXPECT_EQ(view(held_behind, 3000), view(eager_behind, 3000));
}
