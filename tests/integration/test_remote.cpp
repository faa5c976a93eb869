// Remote clients through the real handd: tls:// streams, certificates refused (wrong CA, wrong
// name), Goodbye(UNAUTHORISED) without the read token, garbage on the TLS port; and a viewer
// with the library's defaults over a 2 Mbit/s link (a network namespace's rate-limited lo).
#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <thread>

#include <gtest/gtest.h>
#include <sched.h>
#include <sys/stat.h>
#include <unistd.h>

#include "handd/client.hpp"
#include "tests/client_seam/client_seam.hpp"
#include "tests/integration/daemon_process.hpp"
#include "tests/integration/raw_peer.hpp"
#include "tests/integration/test_pki.hpp"
#include "tests/unit/harness/listen_port.hpp"

namespace handd {
namespace {

using namespace std::chrono_literals;
using testing::DaemonProcess;
using testing::TestPki;

std::string writeToken(const std::string& path, const std::string& token) {
    std::ofstream(path) << token << "\n";
    ::chmod(path.c_str(), 0600);
    return token;
}

// One daemon for the suite: a tls:// listener beside the usual tcp:// and unix: ones, a read
// token required of every TCP client (require_read_token: loopback counts too), a control
// token.
class Tls : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        char tmpl[] = "/tmp/handd-tls-XXXXXX";
        ASSERT_NE(mkdtemp(tmpl), nullptr);
        pki_ = std::make_unique<TestPki>(tmpl);
        read_token_ = writeToken(pki_->dir + "/read.token", "0123456789abcdef0123456789abcdef");
        auth_token_ = writeToken(pki_->dir + "/auth.token", "fedcba9876543210fedcba9876543210");
        const std::string config = pki_->dir + "/handd.toml";
        std::ofstream(config) << "[server]\ntls_cert = \"server.pem\"\ntls_key = \"server.key\"\n"
                                 "read_token_file = \"read.token\"\n"
                                 "auth_token_file = \"auth.token\"\nrequire_read_token = true\n"
                                 "handshake_timeout_ms = 500\n";
        tls_port_ = testing::listenPort();
        daemon_ = std::make_unique<DaemonProcess>(std::vector<std::string>{
            "--config", config, "--listen", "tls://localhost:" + std::to_string(tls_port_)});
    }
    static void TearDownTestSuite() {
        daemon_.reset();
        std::filesystem::remove_all(pki_->dir);
        pki_.reset();
    }
    static std::string tls(const std::string& host = "localhost") {
        return "tls://" + host + ":" + std::to_string(tls_port_);
    }
    static client::Options trusted(const std::string& name) {
        client::Options o;
        o.client_name = name;
        o.tls_ca_file = pki_->ca;
        o.read_token = read_token_;
        return o;
    }
    // What connect() said, "" when it connected.
    static std::string refusal(client::Client& c, const std::string& endpoint,
                               const client::Options& o) {
        try {
            c.connect(endpoint, o);
            return "";
        } catch (const std::runtime_error& e) {
            return e.what();
        }
    }
    static std::uint64_t disconnects(const std::string& reason) {
        client::Client admin; // same uid on the Unix socket: trusted, no token
        client::Options quiet;
        quiet.subscription.set_no_frames(true);
        admin.connect(daemon_->unix(), quiet);
        v1::Control status;
        status.mutable_status();
        const auto d = admin.control(status).status().server().disconnects();
        return d.count(reason) ? d.at(reason) : 0;
    }

    static inline std::unique_ptr<TestPki> pki_;
    static inline std::unique_ptr<DaemonProcess> daemon_;
    static inline std::string read_token_, auth_token_;
    static inline int tls_port_ = 0;
};

TEST_F(Tls, EveryFrameAndLatestStreamOverTls) {
    client::Client logger, viewer;
    auto every = trusted("logger");
    every.subscription.set_delivery(v1::DELIVERY_EVERY_FRAME);
    logger.connect(tls(), every);
    viewer.connect(tls(), trusted("viewer"));
    EXPECT_EQ(logger.welcome().protocol_minor(), 10u);
    v1::ServerMessage m;
    std::uint64_t last = 0;
    int frames = 0;
    while (frames < 500) {
        ASSERT_TRUE(logger.next(m, 5000ms)) << daemon_->log();
        if (!m.has_frame())
            continue;
        if (last != 0) {
            ASSERT_EQ(m.frame().seq(), last + 1) << "a frame lost or reordered over TLS";
        }
        last = m.frame().seq();
        EXPECT_EQ(m.frame().sensors_size(), 15);
        ++frames;
    }
    std::uint64_t latest = 0;
    for (int i = 0; i < 20;) {
        ASSERT_TRUE(viewer.next(m, 5000ms));
        if (!m.has_frame())
            continue;
        EXPECT_GT(m.frame().seq(), latest);
        latest = m.frame().seq();
        ++i;
    }
    // Control over TLS with the control token.
    auto control = trusted("control");
    control.auth_token = auth_token_;
    control.subscription.set_no_frames(true);
    client::Client admin;
    admin.connect(tls(), control);
    EXPECT_GE(admin.status().server().clients(), 3u);
}

TEST_F(Tls, WrongCaOrNameIsRefused) {
    client::Client c;
    auto other = trusted("other-ca");
    other.tls_ca_file = pki_->other_ca;
    const std::string wrong_ca = refusal(c, tls(), other);
    EXPECT_NE(wrong_ca.find("certificate is refused"), std::string::npos) << wrong_ca;
    EXPECT_NE(wrong_ca.find("local issuer"), std::string::npos) << wrong_ca;
    EXPECT_FALSE(c.connected());
    // The certificate names localhost, not the address.
    const std::string wrong_name = refusal(c, tls("127.0.0.1"), trusted("by-address"));
    EXPECT_NE(wrong_name.find("mismatch"), std::string::npos) << wrong_name;
    // And the same client, right CA and name, gets in.
    EXPECT_EQ(refusal(c, tls(), trusted("right")), "");
}

TEST_F(Tls, WithoutTheReadTokenAClearGoodbye) {
    auto none = trusted("no-token");
    none.read_token.clear();
    client::Client c;
    const std::string text = refusal(c, tls(), none);
    EXPECT_NE(text.find("read token"), std::string::npos) << text;
    ASSERT_TRUE(c.goodbye().has_value());
    EXPECT_EQ(c.goodbye()->reason(), v1::GOODBYE_REASON_UNAUTHORISED);
    auto wrong = trusted("wrong-token");
    wrong.read_token = std::string(32, 'a');
    client::Client w;
    EXPECT_NE(refusal(w, tls(), wrong).find("wrong read token"), std::string::npos);
    // require_read_token: plain TCP on loopback too; never the Unix socket.
    client::Options plain;
    client::Client p;
    EXPECT_NE(refusal(p, daemon_->tcp(), plain).find("read token"), std::string::npos);
    client::Client u;
    EXPECT_EQ(refusal(u, daemon_->unix(), plain), "");
    // The control token opens the stream as well.
    auto with_control = trusted("control-token");
    with_control.read_token.clear();
    with_control.auth_token = auth_token_;
    client::Client ct;
    EXPECT_EQ(refusal(ct, tls(), with_control), "");
    // Counted once each session is closed (after its Goodbye's linger).
    const auto until = std::chrono::steady_clock::now() + 10s;
    while (disconnects("unauthorised") < 3 && std::chrono::steady_clock::now() < until)
        std::this_thread::sleep_for(20ms);
    EXPECT_GE(disconnects("unauthorised"), 3u);
}

// Bytes that are no TLS (a plain Hello, noise), or a plain client, on the TLS port: refused,
// counted as tls_failed and logged; and bad bytes after the handshake get the Goodbye any
// client gets, through TLS. The daemon keeps serving TLS clients.
TEST_F(Tls, GarbageOnTheTlsPortIsRefusedCountedAndLogged) {
    const std::uint64_t before = disconnects("tls_failed");
    for (const std::string& bytes : {testing::helloBytes("plain"), std::string(4096, '\x16'),
                                     std::string("GET / HTTP/1.1\r\n\r\n")}) {
        const int fd = testing::connectTcp(tls_port_);
        ASSERT_GE(fd, 0);
        testing::sendAll(fd, bytes);
        const auto ending = testing::awaitEnding(fd, std::chrono::steady_clock::now() + 5s);
        ::close(fd);
        EXPECT_TRUE(ending.closed);
        EXPECT_FALSE(ending.goodbye.has_value());
    }
    client::Client plain;
    EXPECT_NE(refusal(plain, "tcp://127.0.0.1:" + std::to_string(tls_port_), {}), "");
    // A peer that starts no handshake (or stops in its middle) is closed at the handshake
    // deadline, as one that sends no Hello.
    const std::uint64_t timeouts = disconnects("handshake_timeout");
    for (const std::string& bytes : {std::string(), std::string("\x16\x03\x01\x02\x00", 5)}) {
        const int fd = testing::connectTcp(tls_port_);
        ASSERT_GE(fd, 0);
        testing::sendAll(fd, bytes);
        const auto ending = testing::awaitEnding(fd, std::chrono::steady_clock::now() + 10s);
        ::close(fd);
        EXPECT_TRUE(ending.closed) << "still open after 10 s";
    }
    EXPECT_GE(disconnects("handshake_timeout"), timeouts + 2);
    const auto until = std::chrono::steady_clock::now() + 10s;
    while (disconnects("tls_failed") < before + 4 && std::chrono::steady_clock::now() < until)
        std::this_thread::sleep_for(20ms);
    EXPECT_GE(disconnects("tls_failed"), before + 4);
    EXPECT_NE(daemon_->log().find("TLS handshake failed"), std::string::npos);

    client::Client hostile;
    hostile.connect(tls(), trusted("hostile"));
    testing::sendRaw(hostile, std::string("\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff", 10));
    v1::ServerMessage m;
    while (hostile.next(m, 5000ms) && !m.has_goodbye()) {
    }
    ASSERT_TRUE(hostile.goodbye().has_value());
    EXPECT_EQ(hostile.goodbye()->reason(), v1::GOODBYE_REASON_MALFORMED);

    client::Client after;
    after.connect(tls(), trusted("after"));
    int frames = 0;
    while (frames < 10 && after.next(m, 5000ms))
        frames += m.has_frame();
    EXPECT_EQ(frames, 10);
}

// server.tls_client_ca: a client without a certificate of that CA is refused (counted as
// tls_failed), one with it streams.
TEST(MutualTls, OnlyClientsWithACertificateOfTheCaGetIn) {
    char tmpl[] = "/tmp/handd-mtls-XXXXXX";
    ASSERT_NE(mkdtemp(tmpl), nullptr);
    const TestPki pki(tmpl);
    const std::string config = pki.dir + "/handd.toml";
    std::ofstream(config) << "[server]\ntls_cert = \"server.pem\"\ntls_key = \"server.key\"\n"
                             "tls_client_ca = \"ca.pem\"\n";
    const int port = testing::listenPort();
    const std::string tls = "tls://localhost:" + std::to_string(port);
    DaemonProcess daemon({"--config", config, "--listen", tls});
    client::Options o;
    o.tls_ca_file = pki.ca;
    client::Client none;
    EXPECT_THROW(none.connect(tls, o), std::runtime_error) << "no client certificate";
    o.tls_cert_file = pki.other_ca; // self-signed by another CA
    o.tls_key_file = pki.dir + "/other-ca.key";
    client::Client other;
    EXPECT_THROW(other.connect(tls, o), std::runtime_error) << "a certificate of another CA";
    o.tls_cert_file = pki.dir + "/client.pem";
    o.tls_key_file = pki.dir + "/client.key";
    client::Client viewer;
    viewer.connect(tls, o);
    v1::ServerMessage m;
    int frames = 0;
    while (frames < 10 && viewer.next(m, 5000ms))
        frames += m.has_frame();
    EXPECT_EQ(frames, 10);
    EXPECT_NE(daemon.log().find("TLS handshake failed"), std::string::npos);
    std::filesystem::remove_all(pki.dir);
}

// CAP_NET_ADMIN (bit 12) in this process's effective set: what a network namespace and its
// qdisc need.
bool haveNetAdmin() {
    std::ifstream in("/proc/self/status");
    for (std::string line; std::getline(in, line);)
        if (line.rfind("CapEff:", 0) == 0)
            return (std::stoull(line.substr(7), nullptr, 16) >> 12) & 1;
    return false;
}

struct Ages {
    double p50_ms = 0, p99_ms = 0, transmit_ms = 0, rate_hz = 0;
};

// A viewer for `seconds` after a warm-up: each frame's age at receipt (this host's
// CLOCK_MONOTONIC against its tick's), and one frame's transmit time at 2 Mbit/s.
Ages viewOver(const std::string& endpoint, const client::Options& options, double seconds) {
    client::Client viewer;
    viewer.connect(endpoint, options);
    std::vector<double> ages;
    std::vector<std::size_t> sizes;
    v1::ServerMessage m;
    const auto start = std::chrono::steady_clock::now();
    const auto measured = start + 500ms;
    const auto end = measured + std::chrono::duration<double>(seconds);
    while (std::chrono::steady_clock::now() < end && viewer.next(m, 5000ms)) {
        const auto now = std::chrono::steady_clock::now();
        if (!m.has_frame() || now < measured)
            continue;
        const auto now_ns =
            std::chrono::duration_cast<std::chrono::nanoseconds>(now.time_since_epoch()).count();
        ages.push_back(static_cast<double>(now_ns - m.frame().tick_monotonic_ns()) * 1e-6);
        sizes.push_back(m.ByteSizeLong() + 3);
    }
    Ages a;
    if (ages.empty())
        return a;
    std::sort(ages.begin(), ages.end());
    std::sort(sizes.begin(), sizes.end());
    a.p50_ms = ages[ages.size() / 2];
    a.p99_ms = ages[std::min(ages.size() - 1, ages.size() * 99 / 100)];
    // The frame, and the TCP/IP and Ethernet headers tbf counts.
    a.transmit_ms = static_cast<double>(sizes[sizes.size() / 2] + 66) * 8.0 / 2e6 * 1e3;
    a.rate_hz = static_cast<double>(ages.size()) / seconds;
    return a;
}

// Over 2 Mbit/s a 60 Hz viewer's frame takes longer to send than its interval: unpaced, the
// frames written whenever the kernel's send queue is empty queue in the link (77 ms old at
// p50, issue 24), paced the newest goes when the last one was read, about one frame's
// transmit time old, at p99 too (the second viewer's handshake and frames crossed a link
// still busy with the first's: its RTT alone gave it a window of 4, then 2). The library's defaults
// must give the latter: asserted on the default viewer, relative to the transmit time this link
// gives, not to a wall-clock figure.
TEST(SlowLink, TheDefaultViewerGetsFreshFramesOverTwoMegabits) {
    if (!haveNetAdmin())
        GTEST_SKIP() << "no CAP_NET_ADMIN: cannot make a rate-limited network namespace";
    // This thread's own network namespace: what it forks (ip, tc, handd) shares it, nothing
    // is left behind when the test ends.
    ASSERT_EQ(::unshare(CLONE_NEWNET), 0)
        << "unshare(CLONE_NEWNET) failed with CAP_NET_ADMIN: " << std::strerror(errno);
    int status = 0;
    const std::string out =
        testing::runCommand("ip link set lo up 2>&1 && tc qdisc add dev lo root tbf rate 2mbit "
                            "burst 8kb latency 50ms 2>&1",
                            status);
    ASSERT_EQ(status, 0) << "cannot rate-limit the namespace's loopback: " << out;
    DaemonProcess daemon;
    client::Options unpaced;
    unpaced.pace_latest = false;
    const Ages before = viewOver(daemon.tcp(), unpaced, 1.0);
    // 3 s: about 120 frames, so that p99 is not the one frame a loaded host's scheduler
    // held for 100 ms (seen beside two CPU hogs).
    const client::Options defaults;
    const Ages after = viewOver(daemon.tcp(), defaults, 3.0);
    std::printf("2 Mbit/s, 60 Hz LATEST: unpaced p50 %.1f ms p99 %.1f ms (%.1f Hz); defaults "
                "p50 %.1f ms p99 %.1f ms (%.1f Hz); one frame's transmit time %.1f ms\n",
                before.p50_ms, before.p99_ms, before.rate_hz, after.p50_ms, after.p99_ms,
                after.rate_hz, after.transmit_ms);
    ASSERT_GT(after.transmit_ms, 0.0) << "no frames over the link";
    EXPECT_LT(after.p50_ms, 2.0 * after.transmit_ms)
        << "the default viewer's frames queue in the link";
    // One frame on its way: its transmit time and a tick (25 and 27 ms here). A window the
    // link's RTT sized alone kept two to four frames in it (p99 69-73 ms).
    EXPECT_LT(after.p99_ms, 2.0 * after.transmit_ms + 10.0)
        << "some of the default viewer's frames waited behind others in the link";
    EXPECT_GT(after.rate_hz, 5.0) << "frames must keep coming";
}

} // namespace
} // namespace handd
