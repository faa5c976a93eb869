// The server's limits against the real daemon: handshake and partial-message deadlines,
// per-peer and per-transport budgets, the own-uid reserve, the file limit, ping bursts,
// the auth back-off, token files, the control message cap and scene checks.
#include <cmath>
#include <fstream>
#include <thread>

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "handd/client.hpp"
#include "tests/client_seam/client_seam.hpp"
#include "tests/integration/daemon_process.hpp"
#include "tests/integration/raw_peer.hpp"

using namespace handd;
using namespace handd::testing;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

namespace {

std::string writeFile(const std::string& name, const std::string& text, mode_t mode = 0644) {
    const std::string path = ::testing::TempDir() + name;
    std::ofstream(path) << text;
    chmod(path.c_str(), mode);
    return path;
}

std::string config(const std::string& name, const std::string& server_keys) {
    return writeFile(name, "[server]\n" + server_keys);
}

client::Options quiet() {
    client::Options o;
    o.subscription.set_no_frames(true);
    return o;
}

v1::Control statusControl() {
    v1::Control c;
    c.mutable_status();
    return c;
}

std::string sceneFile(const std::string& name, int objects) {
    std::string text;
    for (int i = 0; i < objects; ++i)
        text += "[[object]]\nid = " + std::to_string(i) +
                "\nshape = \"box\"\nhalf_extents = [0.0123456789, 0.0223456789, 0.0323456789]\n"
                "position = [" +
                std::to_string(1.0 + (i % 128) * 0.0712345) + ", " +
                std::to_string(0.5123456789 + (i / 128) * 0.0712345) +
                ", 0.2123456789]\norientation = [0.9238795325, 0.0, 0.3826834323, "
                "0.0]\nmu_max = 0.7123456789\n";
    return writeFile(name, text);
}

int handctl(const std::string& args, std::string* output = nullptr) {
    int status = 0;
    const std::string out = runCommand(std::string(HANDCTL_BIN) + " " + args + " 2>&1", status);
    if (output)
        *output = out;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

} // namespace

TEST(Limits, NoHelloWithinTheHandshakeDeadlineIsAGoodbye) {
    DaemonProcess d({"--config", config("hs.toml", "handshake_timeout_ms = 300\n")});
    const int fd = connectTcp(d.port());
    ASSERT_GE(fd, 0);
    const auto start = Clock::now();
    const Ending end = awaitEnding(fd, start + 10s);
    const auto took = Clock::now() - start;
    close(fd);
    ASSERT_TRUE(end.goodbye.has_value());
    EXPECT_EQ(end.goodbye->reason(), v1::GOODBYE_REASON_TIMEOUT);
    EXPECT_NE(end.goodbye->message().find("no Hello within 300 ms"), std::string::npos);
    EXPECT_TRUE(end.closed);
    EXPECT_GE(took, 250ms); // not before its deadline
    // A client that says Hello in time is unaffected.
    client::Client c;
    c.connect(d.tcp());
    std::this_thread::sleep_for(600ms);
    EXPECT_GT(c.ping().server().monotonic_ns(), 0);
    EXPECT_TRUE(c.connected());
}

TEST(Limits, AMessageDrippingInPastItsDeadlineIsAGoodbye) {
    DaemonProcess d({"--config", config("drip.toml", "partial_message_timeout_ms = 500\n")});
    const int fd = connectTcp(d.port());
    ASSERT_TRUE(sendAll(fd, helloBytes("dripper")));
    ASSERT_TRUE(sendAll(fd, "\x64")); // a 100-byte message announced
    const auto start = Clock::now();
    for (int i = 0; i < 8; ++i) { // a byte every 150 ms: never complete in time
        std::this_thread::sleep_for(150ms);
        sendAll(fd, "\x08");
    }
    const Ending end = awaitEnding(fd, start + 10s);
    close(fd);
    ASSERT_TRUE(end.goodbye.has_value());
    EXPECT_EQ(end.goodbye->reason(), v1::GOODBYE_REASON_TIMEOUT);
    EXPECT_NE(end.goodbye->message().find("incomplete after 500 ms"), std::string::npos);
}

// Every address of 127/8 is the same machine, and any local user may connect from any of them:
// for the per-peer limit they are one peer, so moving to another address gains nothing.
TEST(Limits, PerPeerLimitCountsTheLoopbackRangeAsOnePeer) {
    DaemonProcess d({"--config", config("peer.toml", "max_clients_per_peer = 3\n")});
    std::vector<int> fds;
    for (const char* source : {"127.0.0.7", "127.0.0.8", "127.0.0.9"})
        fds.push_back(connectTcp(d.port(), source));
    for (const char* source : {"127.0.0.7", "127.0.0.10", "127.255.0.1"}) {
        const int over = connectTcp(d.port(), source);
        const Ending refused = awaitEnding(over, Clock::now() + 5s);
        ASSERT_TRUE(refused.goodbye.has_value()) << source;
        EXPECT_EQ(refused.goodbye->reason(), v1::GOODBYE_REASON_SERVER_FULL) << source;
        EXPECT_NE(refused.goodbye->message().find("too many connections from loopback"),
                  std::string::npos)
            << refused.goodbye->message();
        close(over);
    }
    // The Unix socket is another budget, and the daemon's own uid is exempt.
    client::Client local;
    local.connect(d.unix(), quiet());
    EXPECT_TRUE(local.control(statusControl()).ok());
    for (int fd : fds)
        close(fd);
}

// On loopback each local user is a peer of its own (the kernel says whose the socket is): one
// user's idle sessions, which nothing ends, fill that user's slots and no one else's.
TEST(Limits, OneLocalUsersIdleSessionsLeaveOtherUsersTheirSlots) {
    if (geteuid() != 0)
        GTEST_SKIP() << "needs root to connect as another uid";
    DaemonProcess d({"--config", config("uid.toml", "max_clients_per_peer = 3\n")});
    int ready[2];
    ASSERT_EQ(pipe(ready), 0);
    const pid_t child = fork();
    if (child == 0) {
        if (setgid(65534) != 0 || setuid(65534) != 0)
            _exit(3);
        std::string said = "?";
        for (int i = 0; i < 4; ++i) {
            const int fd = connectTcp(d.port());
            if (fd < 0 || !sendAll(fd, helloBytes("idle")))
                _exit(4);
            if (i == 3) { // the fourth of this user's: over its three
                const Ending e = awaitEnding(fd, Clock::now() + 5s);
                said = e.goodbye ? e.goodbye->message() : "no goodbye";
            }
        }
        (void)!write(ready[1], said.data(), said.size());
        pause(); // hold the three until killed
        _exit(0);
    }
    char said[256] = {};
    ASSERT_GT(read(ready[0], said, sizeof(said) - 1), 0);
    EXPECT_NE(std::string(said).find("too many connections from loopback uid 65534 (3 per peer)"),
              std::string::npos)
        << said;
    // Root, over TCP like them, is another peer: its sessions are let in.
    std::vector<int> fds;
    for (int i = 0; i < 3; ++i) {
        fds.push_back(connectTcp(d.port()));
        ASSERT_TRUE(sendAll(fds.back(), helloBytes("root")));
    }
    for (int fd : fds) {
        const Ending e = awaitEnding(fd, Clock::now() + 500ms);
        EXPECT_FALSE(e.goodbye.has_value()) << e.goodbye->message();
        close(fd);
    }
    kill(child, SIGKILL);
    waitpid(child, nullptr, 0);
    close(ready[0]);
    close(ready[1]);
}

TEST(Limits, TheTcpBudgetHoldsForAnyPeer) {
    DaemonProcess d({"--config", config("tcp.toml", "max_clients_per_peer = 100\n"
                                                    "max_tcp_clients = 5\n")});
    std::vector<int> fds;
    for (int i = 0; i < 5; ++i)
        fds.push_back(connectTcp(d.port(), "127.0.0.7"));
    const int over = connectTcp(d.port(), "127.0.0.7");
    const Ending full = awaitEnding(over, Clock::now() + 5s);
    ASSERT_TRUE(full.goodbye.has_value());
    EXPECT_NE(full.goodbye->message().find("5 TCP clients"), std::string::npos);
    close(over);
    for (int fd : fds)
        close(fd);
}

// Peers of another uid fill the Unix budget; handctl, of the daemon's uid, still gets in.
TEST(Limits, TheOwnUidReserveKeepsHandctlIn) {
    if (geteuid() != 0)
        GTEST_SKIP() << "needs root to connect as another uid";
    DaemonProcess d({"--config", config("own.toml", "max_unix_clients = 12\nown_uid_reserved = "
                                                    "4\nmax_clients_per_peer = 100\n")});
    chmod(d.dir().c_str(), 0755);
    chmod(d.socketPath().c_str(), 0777);
    int ready[2];
    ASSERT_EQ(pipe(ready), 0);
    const pid_t child = fork();
    if (child == 0) {
        if (setgid(65534) != 0 || setuid(65534) != 0)
            _exit(3);
        int admitted = 0;
        for (int i = 0; i < 12; ++i) {
            const int fd = connectUnix(d.socketPath());
            if (fd < 0)
                _exit(4);
            const Ending e = awaitEnding(fd, Clock::now() + 300ms);
            admitted += e.goodbye ? 0 : 1;
        }
        const char n = static_cast<char>(admitted);
        (void)!write(ready[1], &n, 1);
        pause(); // hold the slots until killed
        _exit(0);
    }
    char admitted = 0;
    ASSERT_EQ(read(ready[0], &admitted, 1), 1);
    EXPECT_EQ(admitted, 8); // 12 less the 4 reserved
    std::string out;
    EXPECT_EQ(handctl("--connect " + d.unix() + " status", &out), 0) << out;
    // The refused ones end after their Goodbye's linger: poll for the count.
    for (int i = 0; i < 30 && out.find("server_full 4") == std::string::npos; ++i) {
        std::this_thread::sleep_for(100ms);
        handctl("--connect " + d.unix() + " status", &out);
    }
    EXPECT_NE(out.find("server_full 4"), std::string::npos) << out;
    kill(child, SIGKILL);
    waitpid(child, nullptr, 0);
    close(ready[0]);
    close(ready[1]);
}

TEST(Limits, MaxClientsAboveTheHardFileLimitRefusesToStart) {
    const std::string cfg = config("nofile.toml", "max_clients = 5000\nmax_tcp_clients = 5000\n");
    int status = 0;
    const std::string out =
        runCommand("ulimit -n 1024 && ulimit -Hn 1024 && " + std::string(HANDD_BIN) + " --config " +
                       cfg + " --listen unix:/tmp/handd-nofile.sock --duration 2 2>&1",
                   status);
    EXPECT_EQ(WEXITSTATUS(status), 2) << out;
    EXPECT_NE(out.find(cfg + ": server.max_clients: 5000 clients need 5080 descriptors"),
              std::string::npos)
        << out;
    // Below the hard limit the soft one is raised instead.
    const std::string ok = config("nofile_ok.toml", "max_clients = 1500\nmax_tcp_clients = 1500\n");
    const std::string run =
        runCommand("ulimit -Sn 1024 && " + std::string(HANDD_BIN) + " --config " + ok +
                       " --listen unix:/tmp/handd-nofile2.sock --duration 1 2>&1",
                   status);
    EXPECT_EQ(WEXITSTATUS(status), 0) << run;
    EXPECT_NE(run.find("RLIMIT_NOFILE raised"), std::string::npos) << run;
}

// A renderer paused on the Unix socket (LATEST, reading nothing after its Welcome) while a
// 2,000-object scene is loaded: the scene_changed event is larger than the socket's buffers,
// so its write waits, and the renderer is kept past write_timeout (2 s), as protocol.md gives
// a paused renderer latest_unread_timeout; it then reads the event. (It was dropped as
// write_timeout some 2 s after the load; over TCP, with larger buffers, it was kept.)
TEST(Limits, ARendererPausedThroughALargeSceneLoadIsKept) {
    DaemonProcess d;
    client::Client paused, admin;
    client::Options renderer;
    renderer.client_name = "paused renderer";
    paused.connect(d.unix(), renderer);
    admin.connect(d.unix(), quiet());
    v1::Control load;
    for (int i = 0; i < 2000; ++i) {
        v1::Object& o = *load.mutable_load_scene()->add_objects();
        o.set_id(100 + i);
        o.mutable_shape()->set_kind(v1::SHAPE_KIND_BOX);
        o.mutable_shape()->mutable_half_extents()->set_x(0.005);
        o.mutable_shape()->mutable_half_extents()->set_y(0.005);
        o.mutable_shape()->mutable_half_extents()->set_z(0.005);
        o.mutable_world_from_object()->mutable_position()->set_x(1.0 + 0.02 * (i % 50));
        o.mutable_world_from_object()->mutable_position()->set_y(1.0 + 0.02 * (i / 50));
        o.set_mu_max(0.5);
    }
    ASSERT_TRUE(admin.control(load).ok());
    std::this_thread::sleep_for(4s); // twice write_timeout
    v1::Control status;
    status.mutable_status();
    const auto disconnects = admin.control(status).status().server().disconnects();
    EXPECT_EQ(disconnects.count("write_timeout"), 0u) << d.log();
    EXPECT_EQ(disconnects.count("unread"), 0u) << d.log();
    // Back from its pause, it reads the new scene.
    bool changed = false;
    v1::ServerMessage m;
    while (!changed && paused.next(m, 3000ms))
        changed = m.has_event() && m.event().has_scene_changed() &&
                  m.event().scene_changed().scene().objects_size() == 2000;
    EXPECT_TRUE(changed) << "the scene_changed event, after the pause";
    EXPECT_FALSE(paused.goodbye().has_value());
}

// 3000 Pings at once from a client that reads: some are answered, the rest are not, and the
// client stays connected (it used to be dropped as write_timeout).
TEST(Limits, APingBurstIsAnsweredBoundedAndTheClientStays) {
    DaemonProcess d;
    client::Client c;
    c.connect(d.tcp(), quiet());
    std::string burst;
    for (int i = 1; i <= 3000; ++i) {
        v1::ClientMessage m;
        m.mutable_ping()->set_client_time_ns(i);
        burst += delimited(m);
    }
    handd::testing::sendRaw(c, burst);
    int pongs = 0;
    v1::ServerMessage m;
    while (c.next(m, 500ms))
        pongs += m.has_pong() ? 1 : 0;
    EXPECT_GT(pongs, 0);
    EXPECT_LT(pongs, 3000);
    ASSERT_TRUE(c.connected());
    EXPECT_FALSE(c.goodbye().has_value());
    EXPECT_GT(c.ping().server().monotonic_ns(), 0);
}

// FrameRead is a client's word only: before Hello it is a protocol violation; a burst of them
// that lie (seqs never sent, UINT64_MAX, 0) neither drops the client nor stops its stream, and
// on a session that is not paced it changes nothing.
TEST(Limits, FrameReadsBeforeHelloLyingOrUnaskedAreBounded) {
    DaemonProcess d;
    const int early = connectTcp(d.port());
    ASSERT_GE(early, 0);
    v1::ClientMessage read;
    read.mutable_frame_read()->set_seq(1);
    ASSERT_TRUE(sendAll(early, delimited(read)));
    const auto ending = awaitEnding(early, std::chrono::steady_clock::now() + 5s);
    ::close(early);
    ASSERT_TRUE(ending.goodbye.has_value());
    EXPECT_EQ(ending.goodbye->reason(), v1::GOODBYE_REASON_PROTOCOL_VIOLATION);
    EXPECT_NE(ending.goodbye->message().find("Hello before FrameRead"), std::string::npos);

    std::string burst;
    for (int i = 0; i < 30000; ++i) {
        read.mutable_frame_read()->set_seq(i % 3 == 0 ? UINT64_MAX : i % 3 == 1 ? 0 : i);
        burst += delimited(read);
    }
    for (const bool paced : {true, false}) {
        SCOPED_TRACE(paced ? "paced LATEST" : "EVERY_FRAME");
        client::Client c;
        client::Options o;
        o.pace_latest = paced;
        o.max_rate_hz = 0;
        if (!paced)
            o.subscription.set_delivery(v1::DELIVERY_EVERY_FRAME);
        c.connect(d.tcp(), o);
        EXPECT_EQ(c.welcome().subscription().paced(), paced);
        handd::testing::sendRaw(c, burst);
        std::uint64_t last = 0;
        int frames = 0, gaps = 0;
        v1::ServerMessage m;
        while (frames < 300 && c.next(m, 3000ms)) {
            if (m.has_event() && m.event().has_frames_dropped())
                last = m.event().frames_dropped().last_seq(); // told: not a gap
            if (m.has_frame()) {
                gaps += last != 0 && m.frame().seq() != last + 1 ? 1 : 0;
                last = m.frame().seq();
                ++frames;
            }
        }
        EXPECT_EQ(frames, 300) << "the stream stopped";
        EXPECT_FALSE(c.goodbye().has_value());
        if (!paced) {
            EXPECT_EQ(gaps, 0) << "EVERY_FRAME lost frames untold";
        }
    }
}

// 2000 wrong guesses in a burst: a few answered at once, the rest held back, one log line.
TEST(Limits, FailedAuthorisationsBackOffAndAreLoggedOnce) {
    const std::string token = writeFile("good.token", "0123456789abcdef0123456789abcdef\n", 0600);
    DaemonProcess d({"--auth-token-file", token});
    client::Client c;
    c.connect(d.tcp(), quiet());
    std::string burst;
    for (int i = 1; i <= 2000; ++i) {
        v1::ClientMessage m;
        m.mutable_control()->set_request_id(static_cast<std::uint64_t>(i));
        m.mutable_control()->set_auth_token("guess" + std::to_string(i));
        m.mutable_control()->mutable_reset_contacts();
        burst += delimited(m);
    }
    handd::testing::sendRaw(c, burst);
    int replies = 0;
    v1::ServerMessage m;
    const auto until = Clock::now() + 2s;
    while (Clock::now() < until && c.next(m, 200ms))
        replies += m.has_control_reply() ? 1 : 0;
    EXPECT_GE(replies, 5); // the free failures
    EXPECT_LT(replies, 40) << "refusals were not held back";
    std::size_t lines = 0;
    const std::string log = d.log();
    for (std::size_t at = log.find("control refused"); at != std::string::npos;
         at = log.find("control refused", at + 1))
        ++lines;
    EXPECT_LE(lines, 2u) << log.substr(0, 2000);
    // The right token, from another peer, still works at once.
    std::string out;
    EXPECT_EQ(handctl("--connect tcp://127.0.0.1:" + std::to_string(d.port()) + " --token-file " +
                          token + " status",
                      &out),
              0)
        << out;
}

TEST(Limits, TokenFilesAndTokenSources) {
    const std::string loose = writeFile("loose.token", "0123456789abcdef0123456789abcdef\n", 0644);
    int status = 0;
    std::string out = runCommand(std::string(HANDD_BIN) + " --auth-token-file " + loose +
                                     " --listen unix:/tmp/handd-loose.sock --duration 1 2>&1",
                                 status);
    EXPECT_EQ(WEXITSTATUS(status), 2);
    EXPECT_NE(out.find("mode 0644"), std::string::npos) << out;
    const std::string good = writeFile("env.token", "q83vEjRWeJq83vEjRWeJqw\n", 0600);
    DaemonProcess d({"--auth-token-file", good});
    const std::string tcp = " --connect tcp://127.0.0.1:" + std::to_string(d.port());
    out = runCommand("HANDD_TOKEN=q83vEjRWeJq83vEjRWeJqw " + std::string(HANDCTL_BIN) + tcp +
                         " status 2>&1",
                     status);
    EXPECT_EQ(WEXITSTATUS(status), 0) << out;
    EXPECT_EQ(handctl(tcp + " --token q83vEjRWeJq83vEjRWeJqw status", &out), 0) << out;
    EXPECT_NE(out.find("visible to every user in ps"), std::string::npos) << out;
}

TEST(Limits, ListeningBeyondLoopbackIsWarned) {
    int status = 0;
    const std::string out = runCommand(
        std::string(HANDD_BIN) + " --listen tcp://0.0.0.0:0 --duration 0.5 2>&1", status);
    EXPECT_EQ(WEXITSTATUS(status), 0) << out;
    EXPECT_NE(out.find("beyond loopback"), std::string::npos) << out;
    // It names the risk, and what to do instead.
    EXPECT_NE(out.find("without TLS: anyone on the network path can read the frames"),
              std::string::npos)
        << out;
    EXPECT_NE(out.find("listen on tls:// instead"), std::string::npos) << out;
}

// The documented maximum scene (16,384 objects, 1.9 MB as a LoadScene, a 3.3 MB file) loads
// through handctl on the Unix socket and over TCP with a token; one more object is refused.
TEST(Limits, TheMaximumSceneLoadsThroughHandctl) {
    const std::string token = writeFile("scene.token", "0123456789abcdef0123456789abcdef\n", 0600);
    DaemonProcess d({"--auth-token-file", token});
    // An authorised peer (same uid, Unix socket) may send up to 4 MiB, the largest scene with
    // room to spare (checked before that scene makes every frame large); a message over it drops
    // the session as too large before it is read.
    const int unix_fd = connectUnix(d.socketPath());
    ASSERT_GE(unix_fd, 0);
    sendAll(unix_fd, helloBytes());
    std::string over_cap; // a length prefix of 4 MiB + 1, then the start of a body
    for (std::uint64_t n = 4u * 1024 * 1024 + 1; n != 0; n >>= 7)
        over_cap += static_cast<char>((n & 0x7f) | (n >= 0x80 ? 0x80 : 0));
    over_cap += std::string(4096, '\0');
    sendAll(unix_fd, over_cap);
    const Ending over = awaitEnding(unix_fd, Clock::now() + 5s);
    close(unix_fd);
    ASSERT_TRUE(over.goodbye.has_value());
    EXPECT_EQ(over.goodbye->reason(), v1::GOODBYE_REASON_MESSAGE_TOO_LARGE);
    const std::string big = sceneFile("max_scene.toml", 16384);
    client::Client viewer; // streaming before the load: it is told of the new scene
    viewer.connect(d.unix());
    std::string out;
    EXPECT_EQ(handctl("--connect " + d.unix() + " scene load " + big, &out), 0) << out;
    EXPECT_NE(out.find("16384 objects"), std::string::npos) << out;
    // Its SceneChanged (2.2 MiB, written around the scene that was serialised off the loop) holds
    // the file's objects, in its order; the frames from first_seq on carry them all.
    v1::ServerMessage told;
    std::uint64_t first_seq = 0;
    const auto until = Clock::now() + 20s;
    while (first_seq == 0 && Clock::now() < until && viewer.next(told, 1000ms)) {
        if (!told.has_event() || !told.event().has_scene_changed())
            continue;
        const v1::Scene& scene = told.event().scene_changed().scene();
        ASSERT_EQ(scene.objects_size(), 16384);
        for (int i = 0; i < scene.objects_size(); ++i)
            ASSERT_EQ(scene.objects(i).id(), i);
        const v1::Object& last = scene.objects(16383);
        EXPECT_EQ(last.shape().kind(), v1::SHAPE_KIND_BOX);
        EXPECT_EQ(last.shape().half_extents().y(), 0.0223456789);
        EXPECT_EQ(last.world_from_object().position().z(), 0.2123456789);
        EXPECT_EQ(last.mu_max(), 0.7123456789);
        first_seq = told.event().scene_changed().first_seq();
    }
    ASSERT_GT(first_seq, 0u) << "no SceneChanged within 20 s";
    while (Clock::now() < until && viewer.scene().seq() < first_seq && viewer.next(told, 1000ms)) {
    }
    ASSERT_GE(viewer.scene().seq(), first_seq);
    ASSERT_EQ(viewer.scene().objects().size(), 16384);
    EXPECT_EQ(viewer.scene().objects()[16383].id(), 16383);
    EXPECT_EQ(viewer.scene().objects()[16383].world_from_object().position().z(), 0.2123456789);
    viewer.close();
    EXPECT_EQ(handctl("--connect tcp://127.0.0.1:" + std::to_string(d.port()) + " --token-file " +
                          token + " scene load " + big,
                      &out),
              0)
        << out;
    EXPECT_EQ(
        handctl("--connect " + d.unix() + " scene load " + sceneFile("over.toml", 16385), &out), 2);
    EXPECT_NE(out.find("at most 16384 objects"), std::string::npos) << out;
    // A peer not authorised may not send 64 KiB and more.
    const int fd = connectTcp(d.port());
    sendAll(fd, helloBytes());
    v1::ClientMessage m;
    for (int i = 0; i < 1024; ++i) { // about 100 bytes each
        auto* o = m.mutable_control()->mutable_load_scene()->add_objects();
        o->set_id(i);
        o->set_mu_max(0.123456789);
        o->mutable_shape()->set_kind(v1::SHAPE_KIND_BOX);
        o->mutable_shape()->mutable_half_extents()->set_x(0.01);
        o->mutable_shape()->mutable_half_extents()->set_y(0.02);
        o->mutable_shape()->mutable_half_extents()->set_z(0.03);
        o->mutable_world_from_object()->mutable_position()->set_x(0.1 * i);
        o->mutable_world_from_object()->mutable_position()->set_y(0.2);
        o->mutable_world_from_object()->mutable_orientation()->set_w(0.9);
        o->mutable_world_from_object()->mutable_orientation()->set_y(0.3);
    }
    ASSERT_GT(m.ByteSizeLong(), 64u * 1024);
    sendAll(fd, delimited(m));
    const Ending end = awaitEnding(fd, Clock::now() + 5s);
    close(fd);
    ASSERT_TRUE(end.goodbye.has_value());
    EXPECT_EQ(end.goodbye->reason(), v1::GOODBYE_REASON_MESSAGE_TOO_LARGE);
}

// Objects that are no physical objects are refused with a reason and never reach the loop.
TEST(Limits, AbsurdObjectsAreRefusedAndTheLoopGoesOn) {
    DaemonProcess d;
    client::Client local;
    local.connect(d.unix());
    for (int bad = 0; bad < 2; ++bad) {
        v1::Control c;
        auto* o = c.mutable_load_scene()->add_objects();
        o->set_id(1);
        o->mutable_shape()->set_kind(v1::SHAPE_KIND_SPHERE);
        o->mutable_shape()->set_radius(bad == 0 ? 1e300 : 0.05);
        o->mutable_world_from_object()->mutable_orientation()->set_w(bad == 1 ? std::nan("") : 1.0);
        const auto reply = local.control(c);
        EXPECT_FALSE(reply.ok());
        EXPECT_NE(reply.message().find(bad == 0 ? "radius" : "orientation"), std::string::npos)
            << reply.message();
    }
    v1::ServerMessage m;
    std::uint64_t first = 0, last = 0;
    const auto until = Clock::now() + 1s;
    while (Clock::now() < until && local.next(m, 500ms))
        if (m.has_frame())
            (first == 0 ? first : last) = m.frame().seq();
    EXPECT_GT(last, first + 100) << "the loop stopped";
}

// The loop thread's failure is reported and ends the daemon with status 1, not an abort.
TEST(Limits, ALoopFailureExitsWithStatusOne) {
    int status = 0;
    const std::string out =
        runCommand(std::string(HANDD_BIN) + " --fail-after-ticks 200 --listen "
                                            "unix:/tmp/handd-fail.sock --duration 20 2>&1",
                   status);
    ASSERT_TRUE(WIFEXITED(status)) << "killed by a signal: " << out;
    EXPECT_EQ(WEXITSTATUS(status), 1) << out;
    EXPECT_NE(out.find("loop stopped: test aid: failure injected at tick 200"), std::string::npos)
        << out;
}
