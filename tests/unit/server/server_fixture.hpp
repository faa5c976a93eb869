// The server tests' fixture: a Server on loopback TCP and a Unix socket with fake daemon
// hooks and a 1 kHz publisher thread, run over every shard and write-path setting.
#pragma once

#include <atomic>
#include <filesystem>
#include <optional>
#include <thread>

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include "daemon/server/server.hpp"
#include "handd/client.hpp"
#include "tests/unit/server/fd_messages.hpp"
#include "wire/framing.hpp"
#include "wire/version.hpp"

namespace handd::testing {

using namespace std::chrono_literals;

// The daemon's side: a Welcome like the runtime's, and a count of the controls applied.
struct FakeHooks {
    std::atomic<int> controls{0};
    server::DaemonHooks hooks() {
        return {[] {
                    v1::Welcome w;
                    w.set_protocol_major(1);
                    w.set_tick_rate_hz(1000);
                    for (int i = 0; i < 15; ++i)
                        w.mutable_hand()->add_sensors()->set_index(i);
                    w.mutable_scene()->add_objects()->set_id(7);
                    return w;
                },
                [this](const v1::Control& c, std::int64_t) {
                    ++controls;
                    v1::ControlReply r;
                    r.set_ok(true);
                    r.set_message(c.has_reset_contacts() ? "reset" : "done");
                    return r;
                }};
    }
};

// The sanitizers slow every thread several times: the publisher and the deadlines slow down
// with them, so that a reader reading as fast as it can still keeps up.
#ifdef HANDD_SANITIZER_SLOWDOWN
constexpr int kSlowdown = HANDD_SANITIZER_SLOWDOWN;
#else
constexpr int kSlowdown = 1;
#endif

// Every test runs with one io thread and with two (sessions sharded over both), and with
// the tick's frame writes batched through io_uring and sent one sendmsg each.
struct ServerParam {
    int io_threads;
    bool io_uring;
};

class ServerTest : public ::testing::TestWithParam<ServerParam> {
protected:
    void SetUp() override {
        sock_ = (std::filesystem::temp_directory_path() /
                 ("handd-test-" + std::to_string(getpid()) + ".sock"))
                    .string();
        server::ServerConfig config;
        config.listen = {wire::Endpoint::tcp("127.0.0.1", 0), wire::Endpoint::unix(sock_)};
        config.write_timeout = 300ms * kSlowdown;
        config.every_frame_queue = 64;
        config.max_message_bytes = 1024;
        config.auth_token = "sesame";
        config.io_threads = GetParam().io_threads;
        config.io_uring = GetParam().io_uring;
        server_ = std::make_unique<server::Server>(config, hooks_.hooks());
        server_->start();
        tcp_ = server_->boundEndpoints()[0].toString();
        publisher_ = std::thread([this] {
            std::uint64_t seq = 0;
            while (!stop_) {
                auto f = std::make_shared<v1::Frame>();
                f->set_seq(++seq);
                f->set_tick_monotonic_ns(
                    std::chrono::steady_clock::now().time_since_epoch().count());
                for (int i = 0; i < 15; ++i)
                    f->add_sensors()->set_index(i);
                f->add_objects()->set_id(7);
                f->add_openxr_joints()->set_radius(0.01);
                // ~32 KB a frame, so a client that stops reading fills the socket
                // buffers within a second instead of minutes.
                f->mutable_measured()->mutable_joint_angles()->Resize(4000, 0.5);
                server_->publish(std::move(f));
                published_ = seq;
                std::this_thread::sleep_for(1ms * kSlowdown);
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

    FakeHooks hooks_;
    std::unique_ptr<server::Server> server_;
    std::string sock_, tcp_;
    std::thread publisher_;
    std::atomic<bool> stop_{false};
    std::atomic<std::uint64_t> published_{0}; // the newest seq handed to the server
};

// A LATEST client written by hand, so that the test, not a library, says when FrameRead goes.
class RawLatest {
public:
    RawLatest(const std::string& endpoint, bool paced)
        : reader_(1 << 20) {
        const auto ep = wire::Endpoint::parse(endpoint);
        if (ep.kind == wire::Endpoint::Tcp) {
            fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
            sockaddr_in sa{};
            sa.sin_family = AF_INET;
            sa.sin_port = htons(ep.port);
            sa.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
            connected_ = ::connect(fd_, reinterpret_cast<sockaddr*>(&sa), sizeof(sa)) == 0;
        } else {
            fd_ = ::socket(AF_UNIX, SOCK_STREAM, 0);
            sockaddr_un sa{};
            sa.sun_family = AF_UNIX;
            std::snprintf(sa.sun_path, sizeof(sa.sun_path), "%s", ep.path.c_str());
            connected_ = ::connect(fd_, reinterpret_cast<sockaddr*>(&sa), sizeof(sa)) == 0;
        }
        v1::ClientMessage m;
        auto& hello = *m.mutable_hello();
        hello.set_protocol_major(1);
        hello.set_protocol_minor(wire::kProtocolMinor);
        hello.mutable_subscription()->set_delivery(v1::DELIVERY_LATEST);
        hello.mutable_subscription()->set_paced(paced);
        send(m);
        v1::ServerMessage reply;
        while (next(reply, 2000ms * kSlowdown))
            if (reply.has_welcome()) {
                welcome = reply.welcome();
                break;
            }
    }
    ~RawLatest() { ::close(fd_); }
    RawLatest(const RawLatest&) = delete;
    RawLatest& operator=(const RawLatest&) = delete;

    bool connected() const { return connected_ && welcome.session_id() != 0; }
    void frameRead(std::uint64_t seq) {
        v1::ClientMessage m;
        m.mutable_frame_read()->set_seq(seq);
        send(m);
    }
    // The next frame within `timeout`; events and replies are skipped.
    std::optional<v1::Frame> frame(std::chrono::milliseconds timeout) {
        const auto until = std::chrono::steady_clock::now() + timeout;
        v1::ServerMessage m;
        for (auto left = timeout; left.count() > 0;
             left = std::chrono::duration_cast<std::chrono::milliseconds>(
                 until - std::chrono::steady_clock::now()))
            if (next(m, left) && m.has_frame())
                return m.frame();
        return std::nullopt;
    }
    // Every frame that arrives within `wait`, without saying FrameRead for any.
    std::vector<v1::Frame> framesWithin(std::chrono::milliseconds wait) {
        std::vector<v1::Frame> out;
        const auto until = std::chrono::steady_clock::now() + wait;
        while (std::chrono::steady_clock::now() < until)
            if (auto f = frame(std::chrono::duration_cast<std::chrono::milliseconds>(
                    until - std::chrono::steady_clock::now())))
                out.push_back(*f);
        return out;
    }

    v1::Welcome welcome;

private:
    void send(const v1::ClientMessage& m) {
        const auto bytes = wire::encodeDelimited(m);
        EXPECT_EQ(::send(fd_, bytes->data(), bytes->size(), MSG_NOSIGNAL),
                  static_cast<ssize_t>(bytes->size()));
    }
    bool next(v1::ServerMessage& out, std::chrono::milliseconds timeout) {
        return nextServerMessage(fd_, reader_, out, std::chrono::steady_clock::now() + timeout);
    }

    int fd_ = -1;
    bool connected_ = false;
    wire::DelimitedReader reader_;
};

inline client::Options everyFrame() {
    client::Options o;
    o.subscription.set_delivery(v1::DELIVERY_EVERY_FRAME);
    return o;
}

inline std::string paramName(const ::testing::TestParamInfo<ServerParam>& info) {
    return std::to_string(info.param.io_threads) + "shards_" +
           (info.param.io_uring ? "io_uring" : "sendmsg");
}

} // namespace handd::testing

// A build without liburing has the sendmsg path only.
#if HANDD_HAVE_LIBURING
#define HANDD_SHARDS                                                                               \
    ::testing::Values(handd::testing::ServerParam{1, true}, handd::testing::ServerParam{2, true},  \
                      handd::testing::ServerParam{1, false})
#else
#define HANDD_SHARDS                                                                               \
    ::testing::Values(handd::testing::ServerParam{1, false}, handd::testing::ServerParam{2, false})
#endif
