// The Client's kept scene against a scripted server: the frames conflation drops still count,
// a missed change asks for the scene once, frames come out with every object or as sent.
// links: handd_client handd_wire
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <poll.h>
#include <unistd.h>

#include "handd/client.hpp"
#include "tests/unit/client/scene_frames.hpp"
#include "tests/unit/client/unix_listener.hpp"
#include "tests/unit/harness/counting_allocator.hpp"
#include "wire/framing.hpp"

using namespace handd;
using namespace std::chrono_literals;
using handd::testing::bytesOf;
using handd::testing::changedFrame;
using handd::testing::completeFrame;
using handd::testing::g_allocations;
using handd::testing::objectAt;

namespace {

std::string frameMessage(const v1::Frame& f) {
    v1::ServerMessage m;
    *m.mutable_frame() = f;
    return *wire::encodeDelimited(m);
}

std::string eventMessage() {
    v1::ServerMessage m;
    m.mutable_event()->set_monotonic_ns(42);
    return *wire::encodeDelimited(m);
}

// Accepts one client, reads its Hello, writes a Welcome of `minor` and `script` in one write,
// then keeps what the client sends until it closes (at most 5 s).
class ScriptedServer {
public:
    ScriptedServer(std::string script, std::uint32_t minor = client::kProtocolMinor) {
        v1::ServerMessage welcome;
        welcome.mutable_welcome()->set_protocol_major(1);
        welcome.mutable_welcome()->set_protocol_minor(minor);
        thread_ =
            std::thread([this, all = *wire::encodeDelimited(welcome) + script] { serve(all); });
    }
    ~ScriptedServer() { join(); }
    std::string endpoint() const { return listener_.endpoint(); }
    // What the client sent, once it closed.
    std::vector<v1::ClientMessage> received() {
        join();
        return received_;
    }

private:
    void join() {
        if (thread_.joinable())
            thread_.join();
    }
    void serve(const std::string& script) {
        const int fd = listener_.accept();
        if (fd < 0)
            return;
        wire::DelimitedReader reader(1 << 20);
        bool welcomed = false;
        char buf[4096];
        pollfd p{fd, POLLIN, 0};
        while (::poll(&p, 1, 5000) == 1) {
            const ssize_t n = ::read(fd, buf, sizeof(buf));
            if (n <= 0)
                break;
            reader.append(buf, static_cast<std::size_t>(n));
            std::string_view message;
            while (reader.next(message) == wire::DelimitedReader::Status::Message) {
                v1::ClientMessage m;
                m.ParseFromArray(message.data(), static_cast<int>(message.size()));
                received_.push_back(m);
            }
            if (!welcomed) {
                (void)::write(fd, script.data(), script.size());
                welcomed = true;
            }
        }
        ::close(fd);
    }

    handd::testing::UnixListener listener_{"scene"};
    std::vector<v1::ClientMessage> received_;
    std::thread thread_;
};

int sceneRequests(const std::vector<v1::ClientMessage>& sent) {
    int n = 0;
    for (const auto& m : sent)
        n += m.has_scene_request() ? 1 : 0;
    return n;
}

} // namespace

TEST(ClientScene, TheHelloSaysMinor10) {
    ScriptedServer server("");
    client::Client c;
    c.connect(server.endpoint());
    c.close();
    const auto sent = server.received();
    ASSERT_FALSE(sent.empty());
    ASSERT_TRUE(sent[0].has_hello());
    EXPECT_EQ(sent[0].hello().protocol_minor(), 10u)
        << "object deltas (8), two hands (9), the read token (10)";
}

// Frames 2 and 3 are dropped unparsed for 4, the newest: their changes are in the table and
// in the frame handed out, which has every object.
TEST(ClientScene, FramesConflationDropsStillChangeTheScene) {
    const std::string script =
        frameMessage(completeFrame(1, {objectAt(1, 1), objectAt(2, 1), objectAt(3, 1)})) +
        frameMessage(changedFrame(2, 1, {objectAt(1, 2)})) +
        frameMessage(changedFrame(3, 2, {objectAt(2, 3)})) +
        frameMessage(changedFrame(4, 3, {objectAt(3, 4)}));
    ScriptedServer server(script);
    client::Client c;
    c.connect(server.endpoint()); // LATEST, conflating: the default
    v1::ServerMessage m;
    ASSERT_TRUE(c.next(m, 2s));
    ASSERT_TRUE(m.has_frame());
    EXPECT_EQ(m.frame().seq(), 4u); // 1..3 conflated
    const auto whole = completeFrame(4, {objectAt(1, 2), objectAt(2, 3), objectAt(3, 4)});
    EXPECT_EQ(bytesOf(m.frame()), bytesOf(whole));
    EXPECT_TRUE(c.scene().current());
    EXPECT_EQ(c.scene().seq(), 4u);
    ASSERT_EQ(c.scene().objects().size(), 3);
    for (int i = 0; i < 3; ++i)
        EXPECT_EQ(bytesOf(c.scene().objects().Get(i)), bytesOf(whole.objects(i)));
    c.close();
    EXPECT_EQ(sceneRequests(server.received()), 0);
}

TEST(ClientScene, WithoutCompleteObjectsTheFrameIsAsSent) {
    const std::string script = frameMessage(completeFrame(1, {objectAt(1, 1), objectAt(2, 1)})) +
                               frameMessage(changedFrame(2, 1, {objectAt(2, 2)}));
    ScriptedServer server(script);
    client::Options o;
    o.complete_objects = false;
    o.conflate_latest = false;
    client::Client c;
    c.connect(server.endpoint(), o);
    v1::ServerMessage m;
    ASSERT_TRUE(c.next(m, 2s));
    EXPECT_EQ(m.frame().objects_size(), 2);
    ASSERT_TRUE(c.next(m, 2s));
    EXPECT_EQ(bytesOf(m.frame()), bytesOf(changedFrame(2, 1, {objectAt(2, 2)})));
    EXPECT_EQ(bytesOf(*c.scene().find(2)), bytesOf(objectAt(2, 2)));
    EXPECT_EQ(bytesOf(*c.scene().find(1)), bytesOf(objectAt(1, 1)));
}

// A base that is not the frame before: one SceneRequest, however many CHANGED frames follow,
// and the next COMPLETE frame makes the scene current again.
TEST(ClientScene, AMissedChangeAsksForTheSceneOnce) {
    const std::string script = frameMessage(completeFrame(1, {objectAt(1, 1), objectAt(2, 1)})) +
                               frameMessage(changedFrame(3, 2, {objectAt(1, 3)})) +
                               frameMessage(changedFrame(4, 3, {objectAt(2, 4)})) +
                               frameMessage(changedFrame(5, 4, {objectAt(2, 5)}));
    ScriptedServer server(script);
    client::Options o;
    o.subscription.set_delivery(v1::DELIVERY_EVERY_FRAME);
    client::Client c;
    c.connect(server.endpoint(), o);
    v1::ServerMessage m;
    for (std::uint64_t seq : {1u, 3u, 4u, 5u}) {
        ASSERT_TRUE(c.next(m, 2s));
        EXPECT_EQ(m.frame().seq(), seq);
    }
    EXPECT_FALSE(c.scene().current());
    EXPECT_EQ(c.scene().seq(), 1u);
    // The frame handed out has the last poses known, and says it is no complete one.
    EXPECT_EQ(m.frame().objects_scope(), v1::OBJECTS_SCOPE_CHANGED);
    ASSERT_EQ(m.frame().objects_size(), 2);
    EXPECT_EQ(bytesOf(m.frame().objects(1)), bytesOf(objectAt(2, 1)));
    c.close();
    EXPECT_EQ(sceneRequests(server.received()), 1);
}

TEST(ClientScene, TheCompleteFrameAfterTheRequestMendsTheScene) {
    const std::string script = frameMessage(completeFrame(1, {objectAt(1, 1), objectAt(2, 1)})) +
                               frameMessage(changedFrame(3, 2, {objectAt(1, 3)})) +
                               frameMessage(completeFrame(4, {objectAt(1, 4), objectAt(2, 4)})) +
                               frameMessage(changedFrame(5, 4, {objectAt(2, 5)})) +
                               frameMessage(changedFrame(7, 6, {objectAt(2, 7)}));
    ScriptedServer server(script);
    client::Options o;
    o.subscription.set_delivery(v1::DELIVERY_EVERY_FRAME);
    client::Client c;
    c.connect(server.endpoint(), o);
    v1::ServerMessage m;
    for (int i = 0; i < 4; ++i)
        ASSERT_TRUE(c.next(m, 2s));
    EXPECT_TRUE(c.scene().current());
    EXPECT_EQ(bytesOf(m.frame()), bytesOf(completeFrame(5, {objectAt(1, 4), objectAt(2, 5)})));
    ASSERT_TRUE(c.next(m, 2s)); // lost again: asked again
    EXPECT_FALSE(c.scene().current());
    c.close();
    EXPECT_EQ(sceneRequests(server.received()), 2);
}

// A daemon before minor 8 knows no SceneRequest (and never sends CHANGED frames): not asked.
TEST(ClientScene, ADaemonBeforeMinor8IsNotAskedForTheScene) {
    const std::string script = frameMessage(completeFrame(1, {objectAt(1, 1)})) +
                               frameMessage(changedFrame(3, 2, {objectAt(1, 3)}));
    ScriptedServer server(script, 7);
    client::Options o;
    o.subscription.set_delivery(v1::DELIVERY_EVERY_FRAME);
    client::Client c;
    c.connect(server.endpoint(), o);
    v1::ServerMessage m;
    ASSERT_TRUE(c.next(m, 2s));
    ASSERT_TRUE(c.next(m, 2s));
    EXPECT_FALSE(c.scene().current());
    c.close();
    EXPECT_EQ(sceneRequests(server.received()), 0);
}

// Frames without objects (a subscription without CONTENT_OBJECTS) keep no scene.
TEST(ClientScene, NoObjectsInTheSubscriptionNoScene) {
    const std::string script = frameMessage(completeFrame(1, {objectAt(1, 1)}));
    ScriptedServer server(script);
    client::Options o;
    o.subscription.add_contents(v1::CONTENT_SENSORS);
    client::Client c;
    c.connect(server.endpoint(), o);
    v1::ServerMessage m;
    ASSERT_TRUE(c.next(m, 2s));
    EXPECT_TRUE(c.scene().objects().empty());
    EXPECT_FALSE(c.scene().current());
}

// Without complete_objects, what next() returns is a delta on the frame it returned before:
// the changes of the frames conflation dropped are folded in, each object at its newest.
TEST(ClientScene, WithoutCompleteObjectsDroppedChangesAreFoldedIn) {
    const std::string script =
        frameMessage(completeFrame(1, {objectAt(1, 1), objectAt(2, 1), objectAt(3, 1)})) +
        eventMessage() + // conflation stops at it: frame 1 is returned alone
        frameMessage(changedFrame(2, 1, {objectAt(3, 2)})) +
        frameMessage(changedFrame(3, 2, {objectAt(1, 3), objectAt(3, 3)})) +
        frameMessage(changedFrame(4, 3, {})) + eventMessage() +
        frameMessage(changedFrame(5, 4, {objectAt(2, 5)}));
    ScriptedServer server(script);
    client::Options o;
    o.complete_objects = false;
    client::Client c;
    c.connect(server.endpoint(), o);
    v1::ServerMessage m;
    ASSERT_TRUE(c.next(m, 2s));
    EXPECT_EQ(m.frame().seq(), 1u);
    ASSERT_TRUE(c.next(m, 2s));
    ASSERT_TRUE(m.has_event());
    ASSERT_TRUE(c.next(m, 2s));
    // 2 and 3 dropped for 4, which changed nothing itself; in scene order, based on 1.
    EXPECT_EQ(bytesOf(m.frame()), bytesOf(changedFrame(4, 1, {objectAt(1, 3), objectAt(3, 3)})));
    ASSERT_TRUE(c.next(m, 2s));
    ASSERT_TRUE(m.has_event());
    ASSERT_TRUE(c.next(m, 2s)); // nothing dropped: as sent
    EXPECT_EQ(bytesOf(m.frame()), bytesOf(changedFrame(5, 4, {objectAt(2, 5)})));
}

// A COMPLETE frame among those dropped (a new scene): the frame returned is COMPLETE.
TEST(ClientScene, WithoutCompleteObjectsADroppedCompleteFrameMakesItComplete) {
    const std::string script = frameMessage(completeFrame(1, {objectAt(1, 1), objectAt(2, 1)})) +
                               eventMessage() + frameMessage(completeFrame(2, {objectAt(7, 2)})) +
                               frameMessage(changedFrame(3, 2, {}));
    ScriptedServer server(script);
    client::Options o;
    o.complete_objects = false;
    client::Client c;
    c.connect(server.endpoint(), o);
    v1::ServerMessage m;
    ASSERT_TRUE(c.next(m, 2s));
    ASSERT_TRUE(c.next(m, 2s));
    ASSERT_TRUE(c.next(m, 2s));
    EXPECT_EQ(bytesOf(m.frame()), bytesOf(completeFrame(3, {objectAt(7, 2)})));
}

// A frame with every object, read into the message the last one was read into: the objects of
// that last frame are refilled, not freed by the parse and allocated again (with a 1,000-object
// scene, some 5,000 allocations a frame before). What is left is the parse's own: the frame,
// the one object it changes.
TEST(ClientScene, EveryObjectOfTheLastFrameIsReusedForTheNext) {
    std::vector<v1::ObjectFrame> objects;
    for (int i = 0; i < 1000; ++i)
        objects.push_back(objectAt(i, 1));
    std::string script = frameMessage(completeFrame(1, objects));
    for (std::uint64_t seq = 2; seq <= 12; ++seq)
        script += frameMessage(changedFrame(seq, seq - 1, {objectAt(static_cast<int>(seq), seq)}));
    script += eventMessage();
    ScriptedServer server(script);
    client::Options o;
    o.subscription.set_delivery(v1::DELIVERY_EVERY_FRAME); // each frame read, none conflated
    client::Client c;
    c.connect(server.endpoint(), o);
    v1::ServerMessage m;
    ASSERT_TRUE(c.next(m, 2s));
    ASSERT_TRUE(c.next(m, 2s)); // the first CHANGED frame filled: its objects allocated once
    ASSERT_EQ(m.frame().objects_size(), 1000);
    long most = 0;
    for (std::uint64_t seq = 3; seq <= 12; ++seq) {
        const long before = g_allocations.load();
        ASSERT_TRUE(c.next(m, 2s));
        most = std::max(most, g_allocations.load() - before);
        ASSERT_EQ(m.frame().seq(), seq);
        objects[seq - 1] = objectAt(static_cast<int>(seq - 1), seq - 1);
    }
    objects[12] = objectAt(12, 12);
    EXPECT_LT(most, 50);
    EXPECT_EQ(bytesOf(m.frame()), bytesOf(completeFrame(12, objects)));
    // An event between frames: the frame's objects wait for the next frame, which has them all.
    ASSERT_TRUE(c.next(m, 2s));
    EXPECT_TRUE(m.has_event());
    EXPECT_FALSE(c.next(m, 100ms)); // nothing more: the event stays
    EXPECT_TRUE(m.has_event());
}
