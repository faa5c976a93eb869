// ObjectMirror alone: a scene replaced by a COMPLETE frame, changes applied by id, the objects
// changed since a frame written out, and catching up with a mirror further on.
// links: handd_wire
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
