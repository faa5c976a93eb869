// Two-hand frames through the server over real sockets (minor 9): each session's contents cut
// every hand, for LATEST and EVERY_FRAME sessions, object deltas filled in by the client.
// links: handd_server handd_client handd_wire
#include <atomic>
#include <thread>

#include <gtest/gtest.h>

#include "daemon/server/server.hpp"
#include "handd/client.hpp"
#include "handd/hands.hpp"

using namespace handd;
using namespace std::chrono_literals;

namespace {

// Hand h of seq's frame: values that say which hand and which frame they are.
void fillHand(v1::HandFrame& hand, std::uint64_t seq, int h) {
    const double v = static_cast<double>(seq) + 0.5 * h;
    hand.set_side(h == 0 ? v1::HAND_SIDE_RIGHT : v1::HAND_SIDE_LEFT);
    hand.mutable_glove()->set_valid(true);
    hand.mutable_glove()->set_age_ns(1000 + h);
    hand.mutable_measured()->add_joint_angles(v);
    hand.mutable_corrected()->add_joint_angles(-v);
    for (int i = 0; i < 3; ++i) {
        auto* s = hand.add_sensors();
        s->set_index(i);
        s->set_fc(v + i);
    }
    hand.add_openxr_joints()->set_radius(0.01 * (h + 1));
    hand.mutable_wrist()->mutable_raw()->mutable_position()->set_x(v);
}

std::shared_ptr<v1::Frame> twoHandFrame(std::uint64_t seq) {
    auto f = std::make_shared<v1::Frame>();
    f->set_seq(seq);
    for (int h = 0; h < 2; ++h)
        fillHand(*f->add_hands(), seq, h);
    const v1::HandFrame& first = f->hands(0);
    *f->mutable_glove() = first.glove();
    *f->mutable_measured() = first.measured();
    *f->mutable_corrected() = first.corrected();
    *f->mutable_sensors() = first.sensors();
    *f->mutable_openxr_joints() = first.openxr_joints();
    *f->mutable_wrist() = first.wrist();
    auto* o = f->add_objects();
    o->set_id(7);
    o->set_grasp(v1::GRASP_STATE_SECURE_GRASP);
    o->set_hand(1);
    o->mutable_world_from_object()->mutable_position()->set_x(static_cast<double>(seq));
    f->set_objects_scope(seq == 1 ? v1::OBJECTS_SCOPE_COMPLETE : v1::OBJECTS_SCOPE_CHANGED);
    if (seq > 1)
        f->set_objects_base_seq(seq - 1);
    return f;
}

class ServerHands : public ::testing::Test {
protected:
    void SetUp() override {
        server::ServerConfig config;
        config.listen = {wire::Endpoint::tcp("127.0.0.1", 0)};
        server_ = std::make_unique<server::Server>(
            config, server::DaemonHooks{
                        [] {
                            v1::Welcome w;
                            w.set_protocol_major(1);
                            w.set_tick_rate_hz(1000);
                            w.mutable_scene()->add_objects()->set_id(7);
                            w.mutable_hand()->set_side(v1::HAND_SIDE_RIGHT);
                            *w.add_hands() = w.hand();
                            w.add_hands()->set_side(v1::HAND_SIDE_LEFT);
                            return w;
                        },
                        [](const v1::Control&, std::int64_t) { return v1::ControlReply(); }});
        server_->start();
        endpoint_ = server_->boundEndpoints()[0].toString();
        publisher_ = std::thread([this] {
            std::uint64_t seq = 0;
            while (!stop_) {
                server_->publish(twoHandFrame(++seq));
                std::this_thread::sleep_for(1ms);
            }
        });
    }
    void TearDown() override {
        stop_ = true;
        publisher_.join();
        server_->stop();
    }
    std::vector<v1::Frame> frames(client::Client& c, int n) {
        std::vector<v1::Frame> out;
        v1::ServerMessage m;
        while (static_cast<int>(out.size()) < n && c.next(m, 2000ms))
            if (m.has_frame())
                out.push_back(m.frame());
        return out;
    }
    std::unique_ptr<server::Server> server_;
    std::string endpoint_;
    std::thread publisher_;
    std::atomic<bool> stop_{false};
};

} // namespace

TEST_F(ServerHands, EveryFrameSessionsGetEveryHandCutToTheirContents) {
    client::Client sensors, all;
    client::Options o;
    o.subscription.set_delivery(v1::DELIVERY_EVERY_FRAME);
    client::Options s = o;
    s.subscription.add_contents(v1::CONTENT_SENSORS);
    s.subscription.add_contents(v1::CONTENT_OBJECTS);
    sensors.connect(endpoint_, s);
    all.connect(endpoint_, o);
    ASSERT_EQ(client::handCount(all.welcome()), 2);
    EXPECT_EQ(client::handModel(all.welcome(), 1).side(), v1::HAND_SIDE_LEFT);
    const auto cut = frames(sensors, 20);
    const auto whole = frames(all, 20);
    ASSERT_EQ(cut.size(), 20u);
    ASSERT_EQ(whole.size(), 20u);
    for (const v1::Frame& f : cut) {
        ASSERT_EQ(client::handCount(f), 2);
        const client::FrameHand left = client::frameHand(f, 1, sensors.welcome());
        EXPECT_EQ(left.side(), v1::HAND_SIDE_LEFT);
        ASSERT_EQ(left.sensors().size(), 3);
        EXPECT_DOUBLE_EQ(left.sensors()[2].fc(), static_cast<double>(f.seq()) + 0.5 + 2);
        EXPECT_FALSE(left.hasMeasured());
        EXPECT_FALSE(left.hasCorrected());
        EXPECT_EQ(left.openxrJoints().size(), 0);
        EXPECT_EQ(left.glove().age_ns(), 1001) << "timing in every subscription";
        EXPECT_DOUBLE_EQ(left.wrist().raw().position().x(), static_cast<double>(f.seq()) + 0.5);
        EXPECT_FALSE(f.has_measured());
        ASSERT_EQ(f.objects_size(), 1) << "the client fills the objects in";
        EXPECT_EQ(f.objects(0).hand(), 1u);
    }
    for (const v1::Frame& f : whole) {
        const client::FrameHand left = client::frameHand(f, 1, all.welcome());
        ASSERT_TRUE(left.hasMeasured());
        EXPECT_DOUBLE_EQ(left.measured().joint_angles(0), static_cast<double>(f.seq()) + 0.5);
        EXPECT_DOUBLE_EQ(client::frameHand(f, 0, all.welcome()).measured().joint_angles(0),
                         static_cast<double>(f.seq()));
        EXPECT_EQ(left.openxrJoints().size(), 1);
    }
}

TEST_F(ServerHands, LatestSessionsGetEveryHandCutToTheirContents) {
    client::Client c;
    client::Options o;
    o.subscription.add_contents(v1::CONTENT_CORRECTED_HAND);
    c.connect(endpoint_, o);
    const auto got = frames(c, 3);
    ASSERT_EQ(got.size(), 3u);
    for (const v1::Frame& f : got) {
        ASSERT_EQ(f.hands_size(), 2);
        EXPECT_DOUBLE_EQ(f.hands(1).corrected().joint_angles(0),
                         -(static_cast<double>(f.seq()) + 0.5));
        EXPECT_EQ(f.hands(1).sensors_size(), 0);
        EXPECT_FALSE(f.hands(0).has_measured());
        EXPECT_EQ(f.objects_size(), 0);
    }
}
