// Grasp events from the objects the step changed: each change of an object's grasp state is
// one event (from, to, seq), found among the changed objects only, every object after a reset.
// links: handd_runtime
#include <gtest/gtest.h>

#include "daemon/runtime/tick_events.hpp"

using namespace handd;

namespace {

model::TickResult result(std::vector<model::GraspState> grasp, std::vector<int> changed) {
    model::TickResult r;
    for (std::size_t i = 0; i < grasp.size(); ++i) {
        model::ObjectResult o;
        o.id = 10 + static_cast<int>(i);
        o.grasp = grasp[i];
        r.objects.push_back(o);
    }
    r.changed_count = static_cast<int>(changed.size());
    r.changed_objects = changed;
    r.changed_objects.resize(grasp.size());
    return r;
}

} // namespace

TEST(GraspEvents, OneEventPerChangeOfAChangedObject) {
    using G = model::GraspState;
    runtime::TickEvents events;
    std::vector<v1::GraspEvent> got;
    events.setPublisher([&](const v1::Event& e) {
        if (e.has_grasp())
            got.push_back(e.grasp());
    });
    events.resetObjects(3);
    // A result's first step: every object listed; the one already grasped is told.
    events.grasp(result({G::FreeHand, G::Grasping, G::FreeHand}, {0, 1, 2}), 1, 0);
    ASSERT_EQ(got.size(), 1u);
    EXPECT_EQ(got[0].object_id(), 11);
    EXPECT_EQ(got[0].from(), v1::GRASP_STATE_FREE_HAND);
    EXPECT_EQ(got[0].to(), v1::GRASP_STATE_GRASPING);
    EXPECT_EQ(got[0].seq(), 1u);
    // Object 2 moves without a new grasp state, object 1 is secured.
    events.grasp(result({G::FreeHand, G::SecureGrasp, G::FreeHand}, {1, 2}), 2, 0);
    ASSERT_EQ(got.size(), 2u);
    EXPECT_EQ(got[1].object_id(), 11);
    EXPECT_EQ(got[1].from(), v1::GRASP_STATE_GRASPING);
    EXPECT_EQ(got[1].to(), v1::GRASP_STATE_SECURE_GRASP);
    // Nothing changed: nothing told.
    events.grasp(result({G::FreeHand, G::SecureGrasp, G::FreeHand}, {}), 3, 0);
    EXPECT_EQ(got.size(), 2u);
    // A new scene: every object FREE_HAND again, then its first step lists them all.
    events.resetObjects(2);
    events.grasp(result({G::Grasping, G::FreeHand}, {0, 1}), 4, 0);
    ASSERT_EQ(got.size(), 3u);
    EXPECT_EQ(got[2].object_id(), 10);
    EXPECT_EQ(got[2].seq(), 4u);
}
