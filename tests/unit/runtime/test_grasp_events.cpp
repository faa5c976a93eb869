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

// Two hands (minor 9): each event names the hand of its `to` state and of its `from`; a secure
// grasp passing from hand 0 to hand 1 is an event though the state stays SECURE_GRASP.
TEST(GraspEvents, EachEventNamesItsHandsAndAHandOverIsOne) {
    using G = model::GraspState;
    runtime::TickEvents events;
    std::vector<v1::GraspEvent> got;
    events.setPublisher([&](const v1::Event& e) {
        if (e.has_grasp())
            got.push_back(e.grasp());
    });
    events.resetObjects(1);
    auto held = [](G g, int hand) {
        model::TickResult r = result({g}, {0});
        r.objects[0].hand = hand;
        return r;
    };
    events.grasp(held(G::SecureGrasp, 1), 1, 0);
    ASSERT_EQ(got.size(), 1u);
    EXPECT_EQ(got[0].to(), v1::GRASP_STATE_SECURE_GRASP);
    EXPECT_EQ(got[0].hand(), 1u);
    EXPECT_EQ(got[0].from_hand(), 0u);
    events.grasp(held(G::SecureGrasp, 1), 2, 0);
    EXPECT_EQ(got.size(), 1u) << "the same holder: no event";
    events.grasp(held(G::SecureGrasp, 0), 3, 0);
    ASSERT_EQ(got.size(), 2u) << "handed over to hand 0";
    EXPECT_EQ(got[1].from(), v1::GRASP_STATE_SECURE_GRASP);
    EXPECT_EQ(got[1].to(), v1::GRASP_STATE_SECURE_GRASP);
    EXPECT_EQ(got[1].from_hand(), 1u);
    EXPECT_EQ(got[1].hand(), 0u);
    EXPECT_EQ(got[1].seq(), 3u);
    events.grasp(held(G::FreeHand, -1), 4, 0);
    ASSERT_EQ(got.size(), 3u);
    EXPECT_EQ(got[2].hand(), 0u) << "FREE_HAND: no hand";
    EXPECT_EQ(got[2].from_hand(), 0u);
}

// Device events name the hand whose device they are; each hand's presence is its own.
TEST(DeviceEvents, PresenceIsPerHandAndNamesTheHand) {
    runtime::TickEvents events;
    std::vector<v1::DeviceEvent> got;
    events.setPublisher([&](const v1::Event& e) {
        if (e.has_device())
            got.push_back(e.device());
    });
    events.presence(0, v1::DEVICE_ROLE_GLOVE, "sim:a", 1, 1000, 2000);
    events.presence(1, v1::DEVICE_ROLE_GLOVE, "sim:b", 1, 1000, 2000);
    ASSERT_EQ(got.size(), 2u) << "hand 1's glove is found apart from hand 0's";
    EXPECT_EQ(got[0].hand(), 0u);
    EXPECT_EQ(got[1].hand(), 1u);
    EXPECT_EQ(got[1].spec(), "sim:b");
    events.presence(1, v1::DEVICE_ROLE_GLOVE, "sim:b", 1, 1000, 1000 + runtime::kDeviceLostNs);
    ASSERT_EQ(got.size(), 3u);
    EXPECT_FALSE(got[2].connected());
    EXPECT_EQ(got[2].hand(), 1u);
    // A one-hand daemon's event: hand 0, which is not on the wire.
    v1::Event e;
    *e.mutable_device() = got[0];
    EXPECT_EQ(e.device().ByteSizeLong(), [&] {
        v1::DeviceEvent d = got[0];
        d.clear_hand();
        return d.ByteSizeLong();
    }());
}
