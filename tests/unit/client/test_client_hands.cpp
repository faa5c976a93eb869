// The client library's hands of a frame and of a Welcome: Frame.hands when a frame has them,
// the top level (with the Welcome's side) when it does not, never more than kMaxHands.
// links: handd_client
#include <gtest/gtest.h>

#include <stdexcept>

#include "handd/hands.hpp"

using namespace handd;

namespace {

v1::Welcome oneHandWelcome() {
    v1::Welcome w;
    w.mutable_hand()->set_side(v1::HAND_SIDE_LEFT);
    w.mutable_hand()->add_sensors()->set_index(0);
    return w;
}

} // namespace

TEST(ClientHands, AOneHandFrameIsItsTopLevelWithTheWelcomesSide) {
    v1::Frame f;
    f.mutable_glove()->set_age_ns(123);
    f.mutable_tracker()->set_stale(true);
    f.mutable_measured()->add_joint_angles(0.25);
    f.add_sensors()->set_fc(2.5);
    f.add_openxr_joints()->set_radius(0.01);
    f.mutable_wrist()->set_filter_on(true);
    const v1::Welcome w = oneHandWelcome();
    ASSERT_EQ(client::handCount(f), 1);
    ASSERT_EQ(client::handCount(w), 1);
    const client::FrameHand h = client::frameHand(f, 0, w);
    EXPECT_EQ(h.index(), 0);
    EXPECT_EQ(h.side(), v1::HAND_SIDE_LEFT);
    EXPECT_EQ(h.glove().age_ns(), 123);
    EXPECT_TRUE(h.tracker().stale());
    EXPECT_TRUE(h.hasMeasured());
    EXPECT_FALSE(h.hasCorrected());
    EXPECT_DOUBLE_EQ(h.measured().joint_angles(0), 0.25);
    ASSERT_EQ(h.sensors().size(), 1);
    EXPECT_DOUBLE_EQ(h.sensors()[0].fc(), 2.5);
    EXPECT_EQ(h.openxrJoints().size(), 1);
    EXPECT_TRUE(h.wrist().filter_on());
    EXPECT_EQ(&client::handModel(w, 0), &w.hand());
    EXPECT_THROW(client::frameHand(f, 1, w), std::out_of_range);
    EXPECT_THROW(client::handModel(w, 1), std::out_of_range);
}

TEST(ClientHands, ATwoHandFrameIsItsHandsInOrder) {
    v1::Frame f;
    f.add_sensors()->set_fc(1.0); // the top level: hand 0's, as hands[0]
    auto* a = f.add_hands();
    a->set_side(v1::HAND_SIDE_RIGHT);
    a->add_sensors()->set_fc(1.0);
    auto* b = f.add_hands();
    b->set_side(v1::HAND_SIDE_LEFT);
    b->mutable_corrected()->add_joint_angles(0.75);
    b->mutable_glove()->set_age_ns(9);
    b->add_sensors()->set_fc(3.0);
    b->add_sensors()->set_fc(4.0);
    v1::Welcome w = oneHandWelcome();
    w.mutable_hand()->set_side(v1::HAND_SIDE_RIGHT);
    *w.add_hands() = w.hand();
    w.add_hands()->set_side(v1::HAND_SIDE_LEFT);
    ASSERT_EQ(client::handCount(f), 2);
    ASSERT_EQ(client::handCount(w), 2);
    const client::FrameHand h = client::frameHand(f, 1, w);
    EXPECT_EQ(h.index(), 1);
    EXPECT_EQ(h.side(), v1::HAND_SIDE_LEFT);
    EXPECT_TRUE(h.hasCorrected());
    EXPECT_FALSE(h.hasMeasured());
    EXPECT_DOUBLE_EQ(h.corrected().joint_angles(0), 0.75);
    EXPECT_EQ(h.glove().age_ns(), 9);
    ASSERT_EQ(h.sensors().size(), 2);
    EXPECT_DOUBLE_EQ(h.sensors()[1].fc(), 4.0);
    EXPECT_EQ(client::frameHand(f, 0, w).side(), v1::HAND_SIDE_RIGHT);
    EXPECT_EQ(client::handModel(w, 1).side(), v1::HAND_SIDE_LEFT);
}

// A frame or Welcome listing more hands than a daemon drives is read up to kMaxHands.
TEST(ClientHands, MoreHandsThanTheMostAreNotRead) {
    v1::Frame f;
    v1::Welcome w;
    for (int i = 0; i < 1000; ++i) {
        f.add_hands();
        w.add_hands();
    }
    EXPECT_EQ(client::handCount(f), client::kMaxHands);
    EXPECT_EQ(client::handCount(w), client::kMaxHands);
    EXPECT_THROW(client::frameHand(f, client::kMaxHands, w), std::out_of_range);
    EXPECT_THROW(client::handModel(w, client::kMaxHands), std::out_of_range);
}
