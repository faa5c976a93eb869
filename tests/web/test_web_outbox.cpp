// A message larger than a viewer's whole queue budget (a large scene's SceneChanged event) is
// not a slow viewer: it is taken into an empty queue; a viewer that does not read is still
// dropped. The outbox alone, then through the real gateway with a 16,384-object scene.
#include <memory>
#include <string>
#include <thread>

#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include "clients/web/core/outbox.hpp"
#include "handd/client.hpp"
#include "tests/web/web_fixture.hpp"

namespace handd::testing {
namespace {

web::PayloadPtr bytes(std::size_t n) {
    auto p = std::make_shared<web::Payload>();
    p->bytes.assign(n, 'x');
    return p;
}

web::SubscribeItem events(std::uint32_t id) {
    web::SubscribeItem s;
    s.id = id;
    s.channel_id = static_cast<std::uint64_t>(web::Channel::Event);
    return s;
}

TEST(WebOutboxBudget, OneMessageOverTheBudgetIsTakenIntoAnEmptyQueue) {
    web::Outbox o({16, 1000});
    ASSERT_EQ(o.subscribe(events(1)), "");
    EXPECT_TRUE(o.offer(web::Channel::Event, bytes(5000), 0)); // alone: large, not slow
    EXPECT_EQ(o.queuedBytes(), 5000u);
    // Behind it nothing more, however small: a viewer that does not take it is slow.
    EXPECT_FALSE(o.offer(web::Channel::Event, bytes(10), 0));
    EXPECT_FALSE(o.queueText(std::string(10, 't')));
    const auto out = o.next();
    ASSERT_TRUE(out.has_value());
    EXPECT_EQ(out->payload->bytes.size(), 5000u);
    EXPECT_EQ(o.queuedBytes(), 0u);
    // Taken: the budget is whole again.
    EXPECT_TRUE(o.offer(web::Channel::Event, bytes(600), 0));
    EXPECT_TRUE(o.offer(web::Channel::Event, bytes(400), 0)); // exactly the budget
    EXPECT_FALSE(o.offer(web::Channel::Event, bytes(1), 0));
    EXPECT_EQ(o.queuedBytes(), 1000u);
}

TEST(WebOutboxBudget, TwoSubscriptionsOfOneChannelTakeTheLargeMessageTogether) {
    web::Outbox o({16, 1000});
    ASSERT_EQ(o.subscribe(events(1)), "");
    ASSERT_EQ(o.subscribe(events(2)), "");
    EXPECT_TRUE(o.offer(web::Channel::Event, bytes(3000), 0));
    EXPECT_EQ(o.queuedBytes(), 6000u);
    EXPECT_FALSE(o.offer(web::Channel::Event, bytes(3000), 0));
}

// A scene of `n` spheres in a grid beyond the hand's reach, loaded over the daemon's socket.
void loadScene(const DaemonProcess& daemon, int n) {
    v1::Control load;
    for (int i = 0; i < n; ++i) {
        auto* o = load.mutable_load_scene()->add_objects();
        o->set_id(i + 1);
        o->mutable_shape()->set_kind(v1::SHAPE_KIND_SPHERE);
        o->mutable_shape()->set_radius(0.01);
        auto& at = *o->mutable_world_from_object();
        at.mutable_position()->set_x(2.0 + 0.03 * (i % 128));
        at.mutable_position()->set_y(2.0 + 0.03 * (i / 128));
        at.mutable_position()->set_z(0.5);
        // Every field set, as a scene file's objects have them: about 100 bytes an object.
        at.mutable_orientation()->set_w(0.5);
        at.mutable_orientation()->set_x(0.5);
        at.mutable_orientation()->set_y(0.5);
        at.mutable_orientation()->set_z(0.5);
        o->set_mu_max(0.7);
    }
    client::Client control;
    client::Options options;
    options.subscription.set_no_frames(true); // the daemon's uid on its socket: authorised
    control.connect(daemon.unix(), options);
    const v1::ControlReply reply = control.control(load);
    ASSERT_TRUE(reply.ok()) << reply.message();
}

// A raw WebSocket subscribed to the events that never reads, with a small receive buffer.
int silentEventViewer(int port) {
    const int fd = rawConnect(port, 4096);
    sendAll(fd, "GET / HTTP/1.1\r\nHost: 127.0.0.1\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
                "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n"
                "Sec-WebSocket-Protocol: foxglove.websocket.v1\r\n\r\n");
    // The 101 first: bytes behind the upgrade request are not the WebSocket's.
    std::string got;
    while (got.find("\r\n\r\n") == std::string::npos) {
        pollfd p{fd, POLLIN, 0};
        char c;
        if (::poll(&p, 1, 5000) <= 0 || ::recv(fd, &c, 1, 0) != 1)
            break;
        got.push_back(c);
    }
    EXPECT_NE(got.find(" 101 "), std::string::npos) << got;
    const std::string sub = subscribeJson({{1, kEventChannel, 0}});
    // One masked text frame (mask 0: the payload as it is); a subscribe is under 126 bytes.
    EXPECT_LT(sub.size(), 126u);
    const std::string frame = {
        static_cast<char>(0x81), static_cast<char>(0x80 | sub.size()), 0, 0, 0, 0};
    sendAll(fd, frame + sub);
    return fd;
}

TEST(WebBigScene, AnEventViewerKeepsItsConnectionThroughALargeSceneLoad) {
    DaemonProcess daemon;
    GatewayProcess gateway(daemon.unix(), {"--stall-timeout", "30"});
    WsClient viewer(gateway.port());
    viewer.sendText(subscribeJson({{1, kEventChannel, 0}, {2, kFrameChannel, 10}}));
    MessageData d;
    ASSERT_TRUE(nextData(viewer, 2, d)) << gateway.log(); // subscribed and served
    const int silent = silentEventViewer(gateway.port());
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    // The largest scene the README allows: its SceneChanged is over the 1 MiB budget.
    constexpr int kObjects = 16384, kLoads = 4;
    int changed = 0;
    for (int load = 0; load < kLoads; ++load) {
        loadScene(daemon, kObjects);
        bool seen = false;
        const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
        while (!seen && std::chrono::steady_clock::now() < deadline) {
            ASSERT_TRUE(nextData(viewer, 1, d, std::chrono::seconds(20))) << gateway.log();
            v1::Event event;
            ASSERT_TRUE(event.ParseFromString(d.payload));
            if (event.has_scene_changed()) {
                EXPECT_EQ(event.scene_changed().scene().objects_size(), kObjects);
                EXPECT_GT(d.payload.size(), std::size_t{1} << 20);
                seen = true;
                ++changed;
            }
        }
    }
    EXPECT_EQ(changed, kLoads);
    EXPECT_FALSE(viewer.closed());
    ASSERT_TRUE(nextData(viewer, 2, d)) << gateway.log(); // frames still come
    // The one that never reads: its first event is on the wire (and in the kernel's buffers),
    // its second waits, the next finds the queue over its budget.
    EXPECT_NE(gateway.log().find("WebSocket dropped: slow consumer"), std::string::npos)
        << gateway.log();
    EXPECT_TRUE(closedByServer(silent, 5000));
    ::close(silent);
    // The reading viewer was not the one dropped: one drop in the log.
    EXPECT_NE(gateway.log().find("slow consumer (event queue over its budget) (1 so far)"),
              std::string::npos)
        << gateway.log();
    EXPECT_EQ(gateway.log().find("(2 so far)"), std::string::npos) << gateway.log();
}

} // namespace
} // namespace handd::testing
