// The real handd over real sockets: handshake, handlog output, fan-out, slow and hostile peers.
#include <fstream>
#include <set>
#include <sstream>
#include <thread>

#include <google/protobuf/util/json_util.h>
#include <gtest/gtest.h>

#include "handd/client.hpp"
#include "tests/client_seam/client_seam.hpp"
#include "tests/integration/daemon_process.hpp"
#include "wire/framing.hpp"

using namespace handd;
using namespace std::chrono_literals;
using handd::testing::DaemonProcess;

namespace {

client::Options everyFrame(const char* name) {
    client::Options o;
    o.client_name = name;
    o.subscription.set_delivery(v1::DELIVERY_EVERY_FRAME);
    return o;
}

std::vector<v1::Frame> readFrames(client::Client& c, std::size_t n) {
    std::vector<v1::Frame> out;
    v1::ServerMessage m;
    while (out.size() < n && c.next(m, 3000ms))
        if (m.has_frame())
            out.push_back(m.frame());
    return out;
}

v1::Goodbye awaitGoodbye(client::Client& c) {
    v1::ServerMessage m;
    while (c.next(m, 3000ms))
        if (m.has_goodbye())
            return m.goodbye();
    ADD_FAILURE() << "no Goodbye before the connection ended";
    return {};
}

class Daemon : public ::testing::Test {
protected:
    static void SetUpTestSuite() { daemon_ = new DaemonProcess(); }
    static void TearDownTestSuite() {
        delete daemon_;
        daemon_ = nullptr;
    }
    static DaemonProcess* daemon_;
};

DaemonProcess* Daemon::daemon_ = nullptr;

} // namespace

TEST_F(Daemon, WelcomeCarriesHandModelAndScene) {
    for (const auto& ep : {daemon_->tcp(), daemon_->unix()}) {
        client::Client c;
        c.connect(ep);
        const auto& w = c.welcome();
        EXPECT_EQ(w.protocol_major(), 1u);
        EXPECT_DOUBLE_EQ(w.tick_rate_hz(), 1000.0);
        EXPECT_EQ(w.hand().sensors_size(), 15);
        EXPECT_EQ(w.hand().fingers_size(), 5);
        ASSERT_EQ(w.scene().objects_size(), 2);
        EXPECT_EQ(w.scene().objects(0).id(), 1);
        EXPECT_EQ(w.scene().objects(0).shape().kind(), v1::SHAPE_KIND_SPHERE);
        EXPECT_DOUBLE_EQ(w.scene().objects(0).shape().radius(), 0.04);
        EXPECT_EQ(w.scene().objects(1).shape().kind(), v1::SHAPE_KIND_BOX);
        EXPECT_DOUBLE_EQ(w.scene().objects(1).mu_max(), 0.8);
        EXPECT_GT(w.clock().monotonic_ns(), 0);
        auto f = readFrames(c, 1);
        ASSERT_EQ(f.size(), 1u);
        EXPECT_EQ(f[0].sensors_size(), 15);
        EXPECT_EQ(f[0].openxr_joints_size(), 26);
        EXPECT_EQ(f[0].corrected().bones_size(), 20);
    }
}

TEST_F(Daemon, HandlogJsonLinesParseAsFrames) {
    int status = -1;
    const std::string out = handd::testing::runCommand(
        // Every object in every line (else, from minor 8, only those that moved).
        std::string(HANDLOG_BIN) + " --connect " + daemon_->tcp() +
            " --json --count 5 --all-objects",
        status);
    EXPECT_EQ(status, 0);
    std::istringstream lines(out);
    std::string line;
    int n = 0;
    std::uint64_t last = 0;
    while (std::getline(lines, line)) {
        v1::Frame f;
        ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(line, &f).ok()) << line;
        EXPECT_EQ(f.sensors_size(), 15);
        // The objects as the frame carried them (protocol minor 8): every one in the first
        // frame, then those that changed since the frame before, in scene order.
        if (n == 0 || f.objects_scope() != v1::OBJECTS_SCOPE_CHANGED) {
            ASSERT_EQ(f.objects_size(), 2) << line;
            EXPECT_EQ(f.objects(0).id(), 1);
            EXPECT_EQ(f.objects(1).id(), 2);
        } else {
            EXPECT_EQ(f.objects_base_seq(), last) << line;
            ASSERT_LE(f.objects_size(), 2) << line;
            for (int i = 0; i < f.objects_size(); ++i)
                EXPECT_TRUE(f.objects(i).id() == 1 || f.objects(i).id() == 2) << line;
            if (f.objects_size() == 2) {
                EXPECT_LT(f.objects(0).id(), f.objects(1).id()) << "scene order";
            }
        }
        EXPECT_GT(f.seq(), last);
        last = f.seq();
        ++n;
    }
    EXPECT_EQ(n, 5);
}

TEST_F(Daemon, HandlogCsvHasHeaderAndRows) {
    int status = -1;
    const std::string out = handd::testing::runCommand(
        std::string(HANDLOG_BIN) + " --connect " + daemon_->unix() + " --csv --count 3", status);
    EXPECT_EQ(status, 0);
    std::istringstream lines(out);
    std::string header, row;
    std::getline(lines, header);
    EXPECT_EQ(header.rfind("seq,tick,time_s", 0), 0u);
    EXPECT_NE(header.find("s14_state"), std::string::npos);
    EXPECT_NE(header.find("o2_grasp"), std::string::npos);
    EXPECT_EQ(header.substr(header.size() - 14), ",objects_scope");
    int rows = 0;
    const auto commas = std::count(header.begin(), header.end(), ',');
    while (std::getline(lines, row)) {
        EXPECT_EQ(std::count(row.begin(), row.end(), ','), commas);
        ++rows;
    }
    EXPECT_EQ(rows, 3);
}

TEST_F(Daemon, TwoClientsSeeTheSameSequenceNumbers) {
    client::Client a, b;
    a.connect(daemon_->tcp(), everyFrame("a"));
    b.connect(daemon_->unix(), everyFrame("b"));
    auto fa = readFrames(a, 300);
    auto fb = readFrames(b, 300);
    ASSERT_EQ(fa.size(), 300u);
    ASSERT_EQ(fb.size(), 300u);
    // b's Welcome may come well after a's on a loaded host: a reads on (every frame is queued
    // for it) until the two have 150 ticks in common.
    while (fa.back().seq() < fb.front().seq() + 150 && fa.size() < 5000) {
        auto more = readFrames(a, 50);
        ASSERT_FALSE(more.empty());
        fa.insert(fa.end(), more.begin(), more.end());
    }
    std::map<std::uint64_t, std::uint64_t> tick_of;
    for (const auto& f : fa)
        tick_of[f.seq()] = f.tick();
    int common = 0;
    for (const auto& f : fb) {
        auto it = tick_of.find(f.seq());
        if (it != tick_of.end()) {
            EXPECT_EQ(it->second, f.tick());
            ++common;
        }
    }
    EXPECT_GT(common, 100);
}

// Paced LATEST through handd over TCP (clients/lib, pace_latest): after a 300 ms pause the
// library finds one frame waiting, written at the tick after its last read, and the frame
// after it is the newest, not the next seq; the frames held meanwhile are counted as conflated.
TEST_F(Daemon, PacedLatestOverTcpHoldsOneFrameThroughAPause) {
    client::Client c;
    client::Options o;
    o.max_rate_hz = 0;
    o.pace_latest = true;
    o.conflate_latest = false; // one frame at a time, as a client of its own would read
    c.connect(daemon_->tcp(), o);
    ASSERT_TRUE(c.welcome().subscription().paced());
    ASSERT_EQ(readFrames(c, 10).size(), 10u);
    client::Client local;
    local.connect(daemon_->unix());
    v1::Control status;
    status.mutable_status();
    const auto conflated_before = local.control(status).status().server().frames_conflated();
    std::this_thread::sleep_for(300ms);
    const auto after = readFrames(c, 2);
    ASSERT_EQ(after.size(), 2u);
    const auto now = std::chrono::steady_clock::now().time_since_epoch().count();
    EXPECT_GT(now - after[0].tick_monotonic_ns(), 200'000'000LL) << "nothing was held";
    EXPECT_LT(now - after[1].tick_monotonic_ns(), 100'000'000LL);
    EXPECT_GT(after[1].seq(), after[0].seq() + 200);
    EXPECT_GT(local.control(status).status().server().frames_conflated(), conflated_before + 200);
}

TEST_F(Daemon, NonReaderIsDroppedWhileReaderGetsEveryFrame) {
    client::Client reader, stalled, admin;
    reader.connect(daemon_->tcp(), everyFrame("reader"));
    stalled.connect(daemon_->tcp(), everyFrame("stalled")); // never reads again
    client::Options control_only;
    control_only.subscription.set_no_frames(true);
    admin.connect(daemon_->unix(), control_only);

    v1::Control status;
    status.mutable_status();
    const auto before = admin.control(status).status().server().disconnects();
    const std::uint64_t timeouts_before =
        before.count("write_timeout") ? before.at("write_timeout") : 0;

    auto first = readFrames(reader, 1);
    ASSERT_EQ(first.size(), 1u);
    std::uint64_t last = first[0].seq(), received = 0;
    const auto until = std::chrono::steady_clock::now() + 20s;
    bool dropped = false;
    v1::ServerMessage m;
    while (!dropped && std::chrono::steady_clock::now() < until) {
        // Read a batch, then ask; the reader must never see a gap.
        for (int i = 0; i < 500; ++i) {
            ASSERT_TRUE(reader.next(m, 3000ms));
            ASSERT_FALSE(m.has_event() && m.event().has_frames_dropped());
            if (m.has_frame()) {
                ASSERT_EQ(m.frame().seq(), last + 1);
                last = m.frame().seq();
                ++received;
            }
        }
        const auto now = admin.control(status).status().server().disconnects();
        dropped = now.count("write_timeout") && now.at("write_timeout") > timeouts_before;
    }
    EXPECT_TRUE(dropped) << "the stalled client was never dropped";
    EXPECT_GT(received, 1000u);
}

TEST_F(Daemon, OversizedLengthDropsOnlyThatClient) {
    client::Client bad, good;
    bad.connect(daemon_->tcp());
    good.connect(daemon_->tcp(), everyFrame("good"));
    std::string prefix;
    wire::appendVarint(100u << 20, prefix); // claims 100 MiB
    handd::testing::sendRaw(bad, prefix);
    EXPECT_EQ(awaitGoodbye(bad).reason(), v1::GOODBYE_REASON_MESSAGE_TOO_LARGE);
    auto f = readFrames(good, 50);
    ASSERT_EQ(f.size(), 50u);
    for (std::size_t i = 1; i < f.size(); ++i)
        EXPECT_EQ(f[i].seq(), f[i - 1].seq() + 1);
}

TEST_F(Daemon, MalformedMessageDropsOnlyThatClient) {
    client::Client bad, good;
    bad.connect(daemon_->unix());
    good.connect(daemon_->unix());
    std::string msg;
    wire::appendVarint(4, msg);
    msg += std::string("\x0a\xff\xff\xff", 4); // field 1, length that runs past the end
    handd::testing::sendRaw(bad, msg);
    EXPECT_EQ(awaitGoodbye(bad).reason(), v1::GOODBYE_REASON_MALFORMED);
    EXPECT_EQ(readFrames(good, 5).size(), 5u);
}

TEST_F(Daemon, WrongMajorVersionGetsGoodbye) {
    client::Client c;
    EXPECT_THROW(handd::testing::connectAsMajor(c, daemon_->tcp(), 2), std::runtime_error);
    ASSERT_TRUE(c.goodbye().has_value());
    EXPECT_EQ(c.goodbye()->reason(), v1::GOODBYE_REASON_VERSION_MISMATCH);
    EXPECT_NE(c.goodbye()->message().find("major 1"), std::string::npos);
}

TEST_F(Daemon, ControlWithoutAuthorisationIsRefused) {
    client::Options o;
    o.subscription.set_no_frames(true);
    client::Client tcp;
    tcp.connect(daemon_->tcp(), o);
    v1::Control reset;
    reset.mutable_reset_contacts();
    const auto refused = tcp.control(reset);
    EXPECT_FALSE(refused.ok());
    EXPECT_NE(refused.message().find("not authorised"), std::string::npos);
    EXPECT_NE(refused.message().find("TCP clients need the auth token"), std::string::npos)
        << refused.message();
    v1::Control wrong_token = reset;
    wrong_token.set_auth_token("guess");
    // A wrong token is told apart from none: it was said to be missing.
    const auto wrong = tcp.control(wrong_token);
    EXPECT_FALSE(wrong.ok());
    EXPECT_NE(wrong.message().find("not authorised: the auth token given is wrong"),
              std::string::npos)
        << wrong.message();

    // The same user on the Unix socket is trusted, and sees the refusals counted.
    client::Client local;
    local.connect(daemon_->unix(), o);
    v1::Control status;
    status.mutable_status();
    const auto reply = local.control(status);
    EXPECT_TRUE(reply.ok()) << reply.message();
    EXPECT_GE(reply.status().server().control_refused(), 2u);
}

// The frame writes go out through io_uring by default and one sendmsg each when the config
// says so; the daemon says which at start, and clients see the same stream either way.
TEST(WritePath, IoUringByDefaultSendmsgByConfig) {
    DaemonProcess batched;
    const std::string off = ::testing::TempDir() + "handd-no-uring.toml";
    std::ofstream(off) << "[server]\nio_uring = false\n";
    DaemonProcess plain({"--config", off});
    for (auto* d : {&batched, &plain}) {
        client::Client a, b;
        a.connect(d->tcp(), everyFrame("a"));
        b.connect(d->unix(), everyFrame("b"));
        const auto fa = readFrames(a, 200), fb = readFrames(b, 200);
        ASSERT_EQ(fa.size(), 200u);
        ASSERT_EQ(fb.size(), 200u);
        for (std::size_t i = 1; i < fa.size(); ++i) {
            ASSERT_EQ(fa[i].seq(), fa[i - 1].seq() + 1);
            ASSERT_EQ(fb[i].seq(), fb[i - 1].seq() + 1);
        }
        EXPECT_EQ(fa.back().sensors_size(), 15);
    }
    v1::Control status;
    status.mutable_status();
    client::Options quiet;
    quiet.subscription.set_no_frames(true);
    for (auto* d : {&batched, &plain}) {
        client::Client local; // same uid on the Unix socket: trusted
        local.connect(d->unix(), quiet);
        EXPECT_EQ(local.control(status).status().server().write_path(),
                  d == &batched ? "io_uring" : "sendmsg");
    }
    EXPECT_NE(batched.log().find("frame writes: one io_uring submission per tick"),
              std::string::npos)
        << batched.log();
    EXPECT_NE(plain.log().find("frame writes: one sendmsg per client (io_uring off in config)"),
              std::string::npos)
        << plain.log();
}

// The status's first window is 100 ms, so a status asked for as soon as the daemon accepts
// already shows its simulated devices as connected (with 1 s windows it said LOST).
TEST(Status, RightAfterStartShowsTheDevicesConnected) {
    DaemonProcess fresh;
    client::Options quiet;
    quiet.subscription.set_no_frames(true);
    client::Client local;
    local.connect(fresh.unix(), quiet);
    std::this_thread::sleep_for(300ms);
    v1::Control status;
    status.mutable_status();
    const auto reply = local.control(status);
    ASSERT_TRUE(reply.ok()) << reply.message();
    ASSERT_EQ(reply.status().devices_size(), 2);
    for (const auto& d : reply.status().devices()) {
        EXPECT_TRUE(d.connected()) << d.spec();
        EXPECT_GT(d.samples(), 0u) << d.spec();
    }
    EXPECT_GT(reply.status().loop().measured_rate_hz(), 500.0);
}

// The status line's "written" part is the daemon's own share of a frame's age, from its tick
// to its last write issued: none with no client, then a second's p99 and max once one reads.
TEST(DaemonStatusLine, SaysHowLongAfterItsTickEachFrameWasWritten) {
    DaemonProcess d({"--status"});
    const auto statusLines = [&] {
        std::vector<std::string> out;
        std::istringstream in(d.log());
        for (std::string line; std::getline(in, line);)
            if (line.find("| tick ") != std::string::npos)
                out.push_back(line);
        return out;
    };
    for (int i = 0; i < 40 && statusLines().empty(); ++i)
        std::this_thread::sleep_for(100ms);
    ASSERT_FALSE(statusLines().empty()) << d.log();
    EXPECT_NE(statusLines().front().find("| written - |"), std::string::npos)
        << statusLines().front();

    client::Client c;
    c.connect(d.tcp(), everyFrame("written"));
    const std::size_t before = statusLines().size();
    // Frames for long enough that a whole 1 s window closes and a status line reports it.
    const auto end = std::chrono::steady_clock::now() + 2500ms;
    v1::ServerMessage m;
    std::size_t frames = 0;
    while (std::chrono::steady_clock::now() < end && c.next(m, 1000ms))
        frames += m.has_frame() ? 1 : 0;
    EXPECT_GT(frames, 1000u);
    const auto lines = statusLines();
    ASSERT_GT(lines.size(), before + 1) << d.log();
    long p99 = -1, max = -1;
    for (std::size_t i = before; i < lines.size(); ++i) {
        const auto at = lines[i].find("| written p99 ");
        if (at != std::string::npos &&
            std::sscanf(lines[i].c_str() + at, "| written p99 %ldus max %ldus", &p99, &max) == 2)
            break;
    }
    ASSERT_GE(p99, 0) << "no status line with a written window:\n" << d.log();
    // One client on loopback: issued within the second, never before the tick.
    EXPECT_GT(max, 0);
    EXPECT_LE(p99, max);
    EXPECT_LT(max, 1'000'000);
}
