// Which objects a frame lists: those the step changed (OBJECTS_SCOPE_CHANGED since the frame
// before), every one when that is all of them or when asked (COMPLETE).
// links: handd_messages handd_sim
#include <gtest/gtest.h>

#include "messages/frame_builder.hpp"
#include "tests/unit/harness/scenario_runner.hpp"

namespace handd::messages {
namespace {

// A result of three objects (ids 5, 6, 7) of which the step changed `changed`.
model::TickResult threeObjects(const model::TickResult& base, std::vector<int> changed) {
    model::TickResult r = base;
    r.objects.resize(3);
    for (int i = 0; i < 3; ++i) {
        r.objects[static_cast<std::size_t>(i)].id = 5 + i;
        r.objects[static_cast<std::size_t>(i)].world_from_object.position.x = 0.1 * i;
    }
    r.changed_objects = changed;
    r.changed_objects.resize(3);
    r.changed_count = static_cast<int>(changed.size());
    return r;
}

class FrameObjectsTest : public ::testing::Test {
protected:
    FrameObjectsTest()
        : run("roll-sphere", model::Mode::Contact) {
        run.runUntil(0.2);
        timing.seq = 41;
    }
    std::vector<int> ids(const v1::Frame& f) {
        std::vector<int> out;
        for (const auto& o : f.objects())
            out.push_back(o.id());
        return out;
    }
    handd::testing::ScenarioRunner run;
    FrameTiming timing;
};

} // namespace

TEST_F(FrameObjectsTest, TheChangedObjectsSinceTheFrameBefore) {
    v1::Frame f;
    buildFrame(run.model, threeObjects(run.result, {0, 2}), timing, f);
    EXPECT_EQ(f.objects_scope(), v1::OBJECTS_SCOPE_CHANGED);
    EXPECT_EQ(f.objects_base_seq(), 40u);
    EXPECT_EQ(ids(f), (std::vector<int>{5, 7}));
    EXPECT_DOUBLE_EQ(f.objects(1).world_from_object().position().x(), 0.2);
    // None changed: an empty list, still a delta.
    buildFrame(run.model, threeObjects(run.result, {}), timing, f);
    EXPECT_EQ(f.objects_size(), 0);
    EXPECT_EQ(f.objects_scope(), v1::OBJECTS_SCOPE_CHANGED);
}

TEST_F(FrameObjectsTest, EveryObjectWhenAllChangedOrWhenAsked) {
    v1::Frame f;
    buildFrame(run.model, threeObjects(run.result, {0, 1, 2}), timing, f);
    EXPECT_EQ(f.objects_scope(), v1::OBJECTS_SCOPE_COMPLETE);
    EXPECT_EQ(f.objects_base_seq(), 0u);
    EXPECT_EQ(ids(f), (std::vector<int>{5, 6, 7}));
    buildFrame(run.model, threeObjects(run.result, {1}), timing, f, FrameObjects::All);
    EXPECT_EQ(f.objects_scope(), v1::OBJECTS_SCOPE_COMPLETE);
    EXPECT_EQ(ids(f), (std::vector<int>{5, 6, 7}));
    // Reused for a delta afterwards: the base is set again, the list cut.
    buildFrame(run.model, threeObjects(run.result, {1}), timing, f);
    EXPECT_EQ(ids(f), (std::vector<int>{6}));
    EXPECT_EQ(f.objects_base_seq(), 40u);
}

TEST_F(FrameObjectsTest, AResultsFirstStepListsEveryObject) {
    handd::testing::ScenarioRunner fresh("roll-sphere", model::Mode::Contact);
    fresh.tick();
    v1::Frame f;
    buildFrame(fresh.model, fresh.result, timing, f);
    EXPECT_EQ(f.objects_scope(), v1::OBJECTS_SCOPE_COMPLETE);
    EXPECT_EQ(f.objects_size(), static_cast<int>(fresh.result.objects.size()));
}

} // namespace handd::messages
