// The loop-to-io hand-off: a burst the io thread cannot keep up with loses frames, and every
// EVERY_FRAME client is told each one it lost; a control is still answered meanwhile. Events
// keep their place among the frames, and one published while a Welcome is made follows it.
// links: handd_server handd_client handd_wire
#include <atomic>
#include <filesystem>
#include <map>
#include <memory>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <unistd.h>

#include "daemon/server/server.hpp"
#include "handd/client.hpp"
#include "tests/unit/server/fake_hooks.hpp"

using namespace handd;
using namespace std::chrono_literals;

namespace {

server::DaemonHooks hooks() {
    return handd::testing::minimalHooks();
}

// A Welcome that takes as long as the test says: the window in which a session has said
// Hello and is not yet streaming.
struct SlowWelcome {
    server::DaemonHooks hooks() {
        server::DaemonHooks h = ::hooks();
        h.welcome = [this, quick = h.welcome] {
            entered = true;
            while (!release)
                std::this_thread::sleep_for(1ms);
            return quick();
        };
        return h;
    }
    std::atomic<bool> entered{false}, release{false};
};

std::string socketPath(const char* name) {
    return (std::filesystem::temp_directory_path() /
            (std::string(name) + "-" + std::to_string(getpid()) + ".sock"))
        .string();
}

// The event a scene change makes: frames from first_seq on are of the new scene.
v1::Event sceneChanged(std::uint64_t first_seq) {
    v1::Event e;
    e.mutable_scene_changed()->set_first_seq(first_seq);
    e.mutable_scene_changed()->mutable_scene()->add_objects()->set_id(static_cast<int>(first_seq));
    return e;
}

std::shared_ptr<v1::Frame> frame(std::uint64_t seq) {
    auto f = std::make_shared<v1::Frame>();
    f->set_seq(seq);
    for (int i = 0; i < 15; ++i)
        f->add_sensors()->set_index(i);
    return f;
}

} // namespace

TEST(ServerHandoff, FramesLostBeforeTheFanOutAreReportedToEveryFrameClients) {
    const std::string sock = (std::filesystem::temp_directory_path() /
                              ("handd-handoff-" + std::to_string(getpid()) + ".sock"))
                                 .string();
    server::ServerConfig config;
    config.listen = {wire::Endpoint::unix(sock)};
    config.io_threads = 1;
    config.auth_token = "sesame";
    server::Server server(config, hooks());
    server.start();
    client::Options o;
    o.subscription.set_delivery(v1::DELIVERY_EVERY_FRAME);
    client::Client logger;
    logger.connect("unix:" + sock, o);
    client::Options control_only;
    control_only.subscription.set_no_frames(true); // same uid on the Unix socket: authorised
    client::Client handctl;
    handctl.connect("unix:" + sock, control_only);

    // 20,000 frames as fast as the publisher can: made beforehand, so the burst takes a few
    // ms, far more than the hand-off's 1024 in the time even a real-time io thread on a
    // core of its own writes a few hundred.
    constexpr std::uint64_t kFrames = 20000;
    std::vector<std::shared_ptr<v1::Frame>> burst;
    burst.reserve(kFrames);
    for (std::uint64_t seq = 1; seq <= kFrames; ++seq)
        burst.push_back(frame(seq));
    for (const auto& f : burst)
        server.publish(f);
    burst.clear();
    v1::Control status;
    status.mutable_status();
    EXPECT_TRUE(handctl.control(status, 10s).ok());

    std::uint64_t received = 0, reported = 0, last_seq = 0;
    v1::ServerMessage m;
    const auto read = [&](std::uint64_t until, std::chrono::milliseconds wait) {
        while (last_seq < until && received + reported < until && logger.next(m, wait)) {
            if (m.has_frame()) {
                EXPECT_GT(m.frame().seq(), last_seq);
                last_seq = m.frame().seq();
                ++received;
            }
            if (m.has_event() && m.event().has_frames_dropped()) {
                const auto& d = m.event().frames_dropped();
                EXPECT_LE(d.first_seq(), d.last_seq());
                EXPECT_LE(d.count(), d.last_seq() - d.first_seq() + 1);
                reported += d.count();
            }
        }
    };
    read(kFrames, 1000ms);
    // A logger of deltas keeps the frames it queued and loses those offered while its queue is
    // full (each queued frame is a delta on the one before), so on a slow host the burst's
    // newest may be among the lost: one frame more shows that the stream goes on after them.
    server.publish(frame(kFrames + 1));
    read(kFrames + 1, 5000ms);
    EXPECT_EQ(last_seq, kFrames + 1) << "the stream goes on after the losses";
    --received; // the frame after the burst
    EXPECT_GT(reported, 0u) << "the burst did not overflow the hand-off: it tested nothing";
    EXPECT_EQ(received + reported, kFrames)
        << received << " received, " << reported << " reported lost: the rest went silently";
    EXPECT_EQ(server.stats().frames_dropped, reported);
    server.stop();
}

// The loop publishes an event between two frames (a scene change before the first frame of the
// new scene): every client reads it before that frame, whatever the io thread was doing. Each
// round publishes frame, event, frame at once, after a pause in which the io thread went idle,
// so the drain the first frame wakes finds the second one already there.
TEST(ServerHandoff, AnEventReachesEveryClientBeforeTheFramesPublishedAfterIt) {
    const std::string sock = socketPath("handd-event-order");
    server::ServerConfig config;
    config.listen = {wire::Endpoint::unix(sock)};
    config.io_threads = 2;
    server::Server server(config, hooks());
    server.start();
    std::map<std::string, client::Client> clients;
    client::Options logger, renderer;
    logger.subscription.set_delivery(v1::DELIVERY_EVERY_FRAME);
    renderer.max_rate_hz = 0.0; // LATEST, every tick
    for (const auto& [name, options] : {std::pair{"logger", logger},
                                        {"renderer", renderer},
                                        {"logger2", logger},
                                        {"renderer2", renderer}})
        clients[name].connect("unix:" + sock, options);

    constexpr std::uint64_t kRounds = 200;
    std::uint64_t seq = 0;
    for (std::uint64_t round = 0; round < kRounds; ++round) {
        std::this_thread::sleep_for(1ms);
        server.publish(frame(++seq));
        server.publishEvent(sceneChanged(seq + 1));
        server.publish(frame(++seq));
    }
    for (auto& [name, c] : clients) {
        std::uint64_t told = 0; // the newest first_seq read so far
        std::uint64_t events = 0, frames = 0, last_seq = 0;
        v1::ServerMessage m;
        while (last_seq < seq && c.next(m, 5000ms)) {
            if (m.has_event() && m.event().has_scene_changed()) {
                told = std::max(told, m.event().scene_changed().first_seq());
                ++events;
            }
            if (!m.has_frame())
                continue;
            ++frames;
            last_seq = m.frame().seq();
            // The second frame of each round, seq 2k, is the first of the event's scene.
            if (last_seq % 2 == 0) {
                ASSERT_GE(told, last_seq) << name << ": frame " << last_seq << " came before "
                                          << "the event published before it";
            }
        }
        EXPECT_EQ(last_seq, seq) << name;
        EXPECT_EQ(events, kRounds) << name << ": every event arrives";
        EXPECT_GT(frames, 0u) << name;
    }
    server.stop();
}

// A scene changed while a client's Welcome was being made: the Welcome may have the old scene,
// so the event is not lost but follows the Welcome.
TEST(ServerHandoff, AnEventPublishedWhileAWelcomeIsMadeFollowsTheWelcome) {
    const std::string sock = socketPath("handd-event-welcome");
    server::ServerConfig config;
    config.listen = {wire::Endpoint::unix(sock)};
    config.io_threads = 1;
    SlowWelcome hooks;
    server::Server server(config, hooks.hooks());
    server.start();
    client::Client c;
    std::thread connecting([&] { c.connect("unix:" + sock); });
    for (int i = 0; i < 5000 && !hooks.entered; ++i)
        std::this_thread::sleep_for(1ms);
    ASSERT_TRUE(hooks.entered);
    server.publishEvent(sceneChanged(42));
    std::this_thread::sleep_for(100ms); // fanned out meanwhile, while the Welcome waits
    hooks.release = true;
    connecting.join();
    ASSERT_TRUE(c.connected());
    v1::ServerMessage m;
    ASSERT_TRUE(c.next(m, 2000ms)) << "the event was lost";
    ASSERT_TRUE(m.has_event() && m.event().has_scene_changed()) << m.ShortDebugString();
    EXPECT_EQ(m.event().scene_changed().first_seq(), 42u);
    // And the session streams as any other: later events come once each.
    server.publishEvent(sceneChanged(43));
    ASSERT_TRUE(c.next(m, 2000ms));
    EXPECT_EQ(m.event().scene_changed().first_seq(), 43u);
    server.stop();
}
