// handd-web's foxglove.websocket.v1 stream from a C++ client: the handshake, the advertised
// channels and schemas, frames decoded with that schema alone against the client library's; the
// scene update following a loaded scene.
#include <cmath>
#include <map>
#include <thread>

#include <foxglove/scene_update.pb.h>
#include <google/protobuf/descriptor.pb.h>
#include <google/protobuf/dynamic_message.h>
#include <google/protobuf/util/json_util.h>
#include <google/protobuf/util/message_differencer.h>
#include <nlohmann/json.hpp>

#include "handd/client.hpp"
#include "handd/subscriptions.hpp"
#include "tests/web/library_frames.hpp"
#include "tests/web/web_fixture.hpp"

namespace handd::testing {

DaemonProcess* WebStream::daemon_ = nullptr;
GatewayProcess* WebStream::gateway_ = nullptr;

namespace {

using nlohmann::json;
namespace pb = google::protobuf;

json nextText(WsClient& c) {
    WsClient::Message m;
    for (int i = 0; i < 100; ++i)
        if (c.read(m, std::chrono::seconds(5)) && m.text)
            return json::parse(m.data);
    return {};
}

std::string unbase64(const std::string& in) {
    std::string out;
    int bits = 0, value = 0;
    for (const char c : in) {
        const char* a = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
        const char* p = std::strchr(a, c);
        if (c == '=' || p == nullptr)
            break;
        value = (value << 6) | static_cast<int>(p - a);
        bits += 6;
        if (bits >= 8) {
            bits -= 8;
            out.push_back(static_cast<char>((value >> bits) & 0xff));
        }
    }
    return out;
}

// A pool built from a channel's advertised schema alone (none of this binary's own types).
struct SchemaPool {
    pb::DescriptorPool pool;
    pb::DynamicMessageFactory factory{&pool};
    const pb::Descriptor* type = nullptr;
    SchemaPool(const json& channel) {
        pb::FileDescriptorSet set;
        EXPECT_TRUE(set.ParseFromString(unbase64(channel["schema"].get<std::string>())));
        for (const auto& file : set.file())
            EXPECT_NE(pool.BuildFile(file), nullptr) << file.name();
        type = pool.FindMessageTypeByName(channel["schemaName"].get<std::string>());
    }
    std::string json(const std::string& bytes) {
        std::unique_ptr<pb::Message> m(factory.GetPrototype(type)->New());
        EXPECT_TRUE(m->ParseFromString(bytes));
        std::string out;
        EXPECT_TRUE(pb::util::MessageToJsonString(*m, &out).ok());
        return out;
    }
};

TEST_F(WebStream, HandshakeServerInfoAndAdvertise) {
    WsClient c(gateway_->port());
    EXPECT_EQ(c.protocol(), "foxglove.websocket.v1");
    const json info = nextText(c);
    EXPECT_EQ(info["op"], "serverInfo");
    EXPECT_EQ(info["name"], "handd-web");
    const json ad = nextText(c);
    ASSERT_EQ(ad["op"], "advertise");
    std::map<std::string, json> by_topic;
    for (const auto& ch : ad["channels"])
        by_topic[ch["topic"]] = ch;
    const std::map<std::string, std::pair<int, std::string>> expected = {
        {"/handd/frame", {kFrameChannel, "handd.v1.Frame"}},
        {"/handd/scene", {kSceneChannel, "foxglove.SceneUpdate"}},
        {"/handd/event", {kEventChannel, "handd.v1.Event"}},
        {"/handd/status", {kStatusChannel, "handd.v1.Status"}},
        {"/handd/welcome", {kWelcomeChannel, "handd.v1.Welcome"}}};
    ASSERT_EQ(by_topic.size(), expected.size());
    for (const auto& [topic, want] : expected) {
        const json& ch = by_topic[topic];
        EXPECT_EQ(ch["id"], want.first) << topic;
        EXPECT_EQ(ch["encoding"], "protobuf") << topic;
        EXPECT_EQ(ch["schemaName"], want.second) << topic;
        SchemaPool schema(ch);
        EXPECT_NE(schema.type, nullptr) << topic << ": the schema lacks its own type";
    }
    // The scene's schema brings Google's Timestamp with it: the set is self-contained.
    SchemaPool scene(by_topic["/handd/scene"]);
    EXPECT_NE(scene.pool.FindMessageTypeByName("google.protobuf.Timestamp"), nullptr);
}

TEST_F(WebStream, FramesDecodedWithTheAdvertisedSchemaAreTheClientLibrarysFrames) {
    // The library's own frames of the same ticks, every one, on a thread of their own.
    client::Options options;
    options.subscription = client::everyFrameSubscription();
    LibraryFrames<std::string> reference(daemon_->tcp(), options, [](const v1::Frame& f) {
        std::string text; // the frame as JSON, compared with the gateway's
        (void)pb::util::MessageToJsonString(f, &text);
        return text;
    });
    auto& library = reference.frames;
    WsClient c(gateway_->port());
    (void)nextText(c);
    const json ad = nextText(c);
    json frame_channel;
    for (const auto& ch : ad["channels"])
        if (ch["topic"] == "/handd/frame")
            frame_channel = ch;
    SchemaPool schema(frame_channel);
    ASSERT_NE(schema.type, nullptr);
    c.sendText(subscribeJson({{7, kFrameChannel, 0}}));
    // 30 frames of the gateway first, read as they come (a viewer that stopped reading would
    // be dropped), then the library's of the same seqs.
    std::vector<std::pair<std::uint64_t, std::string>> gateway_frames;
    std::uint64_t last_seq = 0;
    for (int i = 0; i < 30; ++i) {
        MessageData d;
        ASSERT_TRUE(nextData(c, 7, d)) << gateway_->log();
        const std::string decoded = schema.json(d.payload);
        const json j = json::parse(decoded);
        const std::uint64_t seq = std::stoull(j["seq"].get<std::string>());
        EXPECT_GT(seq, last_seq); // newest first: never an older frame after a newer one
        last_seq = seq;
        EXPECT_EQ(d.timestamp_ns, std::stoull(j["tickWallNs"].get<std::string>()));
        gateway_frames.emplace_back(seq, decoded);
    }
    reference.waitFor(last_seq);
    int compared = 0;
    {
        std::lock_guard lock(reference.mutex);
        for (const auto& [seq, decoded] : gateway_frames)
            if (const auto it = library.find(seq); it != library.end()) {
                EXPECT_EQ(decoded, it->second) << "seq " << seq;
                ++compared;
            }
    }
    reference.stop();
    // Not every one: a reference that fell behind on a loaded host and connected again has gaps.
    EXPECT_GE(compared, 5);
}

TEST_F(WebStream, MaxRateHzThinsTheFrames) {
    WsClient c(gateway_->port());
    c.sendText(subscribeJson({{1, kFrameChannel, 20}}));
    MessageData first, d;
    ASSERT_TRUE(nextData(c, 1, first));
    // At most 20 a second: ten more frames span at least ten periods less the schedule's
    // half-period slack on the daemon's clock (unthinned, at 1 kHz, they would span ~10 ms).
    for (int i = 0; i < 10; ++i)
        ASSERT_TRUE(nextData(c, 1, d));
    EXPECT_GE(d.timestamp_ns - first.timestamp_ns, 200'000'000u);
}

TEST_F(WebStream, AnAckedSubscriptionHasOneFrameInFlightAndThenTheNewest) {
    WsClient c(gateway_->port());
    c.sendText(R"({"op":"subscribe","subscriptions":[{"id":9,"channelId":1,"acked":true}]})");
    MessageData first, d;
    ASSERT_TRUE(nextData(c, 9, first));
    // Unacknowledged: no second frame, however long the daemon ticks meanwhile.
    EXPECT_FALSE(nextData(c, 9, d, std::chrono::milliseconds(500)));
    c.sendText(R"({"op":"ack","subscriptionId":9})");
    ASSERT_TRUE(nextData(c, 9, d));
    v1::Frame a, b;
    ASSERT_TRUE(a.ParseFromString(first.payload));
    ASSERT_TRUE(b.ParseFromString(d.payload));
    // The frame after the ack is of a tick after the wait (the daemon's clock), not the one
    // after the first.
    EXPECT_GE(b.tick_wall_ns() - a.tick_wall_ns(), 250'000'000);
    EXPECT_FALSE(nextData(c, 9, d, std::chrono::milliseconds(200)));
}

TEST_F(WebStream, WelcomeIsLatchedAndSceneHasHandsAndObjects) {
    WsClient c(gateway_->port());
    c.sendText(subscribeJson({{3, kWelcomeChannel, 0}, {4, kSceneChannel, 0}}));
    MessageData w;
    ASSERT_TRUE(nextData(c, 3, w));
    v1::Welcome welcome;
    ASSERT_TRUE(welcome.ParseFromString(w.payload));
    EXPECT_EQ(welcome.scene().objects_size(), 2); // the daemon's two-object scene
    MessageData s;
    ASSERT_TRUE(nextData(c, 4, s));
    pb::DescriptorPool pool; // foxglove.SceneUpdate from its advertised schema is checked above;
    const json j = json::parse([&] {
        // decode with the gateway's own advertised schema once more, as a viewer would
        WsClient a(gateway_->port());
        (void)nextText(a);
        const json ad = nextText(a);
        for (const auto& ch : ad["channels"])
            if (ch["topic"] == "/handd/scene") {
                SchemaPool schema(ch);
                return schema.json(s.payload);
            }
        return std::string("{}");
    }());
    ASSERT_TRUE(j.contains("entities"));
    std::map<std::string, json> entities;
    for (const auto& e : j["entities"])
        entities[e["id"]] = e;
    ASSERT_TRUE(entities.count("hand0"));
    ASSERT_TRUE(entities.count("objects"));
    EXPECT_EQ(entities["hand0"]["frameId"], "world");
    // 26 OpenXR joints, 25 bones between them; a sphere per sensor too.
    EXPECT_GE(entities["hand0"]["spheres"].size(), 26u);
    EXPECT_EQ(entities["hand0"]["cylinders"].size(), 25u);
    // The sphere object and the box object.
    EXPECT_EQ(entities["objects"]["spheres"].size(), 1u);
    EXPECT_EQ(entities["objects"]["cubes"].size(), 1u);
    EXPECT_DOUBLE_EQ(entities["objects"]["spheres"][0]["size"]["x"].get<double>(), 0.08);
}

TEST_F(WebStream, StatusComesAndUnsubscribeStopsAChannel) {
    WsClient c(gateway_->port());
    c.sendText(subscribeJson({{5, kStatusChannel, 0}, {6, kFrameChannel, 0}}));
    MessageData d;
    ASSERT_TRUE(nextData(c, 5, d, std::chrono::seconds(15)));
    v1::Status status;
    ASSERT_TRUE(status.ParseFromString(d.payload));
    EXPECT_EQ(status.devices_size(), 2);
    ASSERT_TRUE(nextData(c, 6, d));
    c.sendText(R"({"op":"unsubscribe","subscriptionIds":[6]})");
    // Frames already on their way may still come; then none.
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    WsClient::Message m;
    while (c.read(m, std::chrono::milliseconds(50))) {
    }
    int frames = 0;
    const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(500);
    while (std::chrono::steady_clock::now() < until)
        if (c.read(m, std::chrono::milliseconds(50)) && messageData(m, d) && d.subscription == 6)
            ++frames;
    EXPECT_EQ(frames, 0);
}

} // namespace
} // namespace handd::testing

namespace handd::testing {

// A scene loaded while a viewer watches /handd/scene: its updates draw the new objects, each
// with its own shape and size, found by id whatever the order (ids descending here, shapes
// in turn), and nothing of the old scene.
TEST(WebScene, ALoadedSceneIsDrawnWithEachObjectsShape) {
    DaemonProcess daemon;
    GatewayProcess gateway(daemon.unix());
    WsClient c(gateway.port());
    c.sendText(subscribeJson({{4, kSceneChannel, 0}}));
    MessageData s;
    foxglove::SceneUpdate update;
    ASSERT_TRUE(nextData(c, 4, s));
    ASSERT_TRUE(update.ParseFromString(s.payload));

    constexpr int kObjects = 300;
    v1::Control load;
    for (int i = 0; i < kObjects; ++i) {
        auto* o = load.mutable_load_scene()->add_objects();
        o->set_id(1000 - i);
        auto& shape = *o->mutable_shape();
        const double size = 0.002 + 0.0001 * i; // each object's own: tells them apart
        shape.set_kind(static_cast<v1::ShapeKind>(1 + i % 3));
        if (shape.kind() == v1::SHAPE_KIND_BOX) {
            shape.mutable_half_extents()->set_x(size);
            shape.mutable_half_extents()->set_y(size);
            shape.mutable_half_extents()->set_z(size);
        } else {
            shape.set_radius(size);
            shape.set_half_height(size);
        }
        // A grid beyond the hand's reach: nothing moves them.
        o->mutable_world_from_object()->mutable_position()->set_x(1.0 + 0.05 * i);
        o->mutable_world_from_object()->mutable_position()->set_y(1.0);
        o->mutable_world_from_object()->mutable_orientation()->set_w(1.0);
    }
    client::Client control;
    client::Options control_only;
    control_only.subscription.set_no_frames(true); // the daemon's uid on its socket: authorised
    control.connect(daemon.unix(), control_only);
    const v1::ControlReply reply = control.control(load);
    ASSERT_TRUE(reply.ok()) << reply.message();

    const foxglove::SceneEntity* objects = nullptr;
    for (int i = 0; i < 200 && objects == nullptr; ++i) {
        ASSERT_TRUE(nextData(c, 4, s));
        ASSERT_TRUE(update.ParseFromString(s.payload));
        for (const auto& e : update.entities())
            if (e.id() == "objects" &&
                e.spheres_size() + e.cylinders_size() + e.cubes_size() == kObjects)
                objects = &e;
    }
    ASSERT_NE(objects, nullptr) << "no update drew the loaded scene";
    EXPECT_EQ(objects->spheres_size(), kObjects / 3);
    EXPECT_EQ(objects->cylinders_size(), kObjects / 3);
    EXPECT_EQ(objects->cubes_size(), kObjects / 3);
    // Object i stands at x = 1 + 0.05 i with its size 0.002 + 0.0001 i: diameter, or full edge.
    const auto check = [](const foxglove::Pose& pose, double full, int kind) {
        const int i = static_cast<int>(std::lround((pose.position().x() - 1.0) / 0.05));
        EXPECT_EQ(i % 3 + 1, kind) << "object " << i;
        EXPECT_NEAR(full, 2 * (0.002 + 0.0001 * i), 1e-12) << "object " << i;
    };
    for (const auto& p : objects->spheres())
        check(p.pose(), p.size().x(), v1::SHAPE_KIND_SPHERE);
    for (const auto& p : objects->cylinders())
        check(p.pose(), p.size().z(), v1::SHAPE_KIND_CYLINDER);
    for (const auto& p : objects->cubes())
        check(p.pose(), p.size().y(), v1::SHAPE_KIND_BOX);
}

} // namespace handd::testing

namespace handd::testing {

// The gateway builds frames only while some viewer wants one. A viewer with two subscriptions,
// one wanting every frame and one acked, drops the first while the acked one waits for its ack
// (handd at 2 Hz: no frame comes between): once it acks, its next frame comes. The gateway
// must learn of the ack whatever it last heard of the viewer's wants.
TEST(WebWants, AnAckAfterAnUnsubscribeBringsTheNextFrame) {
    DaemonProcess daemon({"--rate", "2"});
    GatewayProcess gateway(daemon.unix()); // this viewer alone: no other wants hide its own
    WsClient c(gateway.port());
    c.sendText(R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":1},)"
               R"({"id":2,"channelId":1,"acked":true}]})");
    MessageData d;
    ASSERT_TRUE(nextData(c, 2, d)); // a tick's frame, to both: 2 is in flight until acked
    c.sendText(R"({"op":"unsubscribe","subscriptionIds":[1]})");
    c.sendText(R"({"op":"ack","subscriptionId":2})");
    ASSERT_TRUE(nextData(c, 2, d, std::chrono::seconds(5))) << "no frame after the ack";
    v1::Frame f;
    EXPECT_TRUE(f.ParseFromString(d.payload));
}

} // namespace handd::testing
