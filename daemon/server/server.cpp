// The server: acceptors, io and worker threads, the loop-to-io frame hand-off, stats.
#include "daemon/server/server.hpp"

#include <atomic>
#include <filesystem>
#include <future>
#include <list>
#include <mutex>
#include <stdexcept>
#include <thread>

#include <asio.hpp>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/socket.h>

#include "daemon/server/log.hpp"
#include "daemon/server/session.hpp"
#include "daemon/server/session_manager.hpp"

namespace handd::server {

namespace {

using Protocol = asio::generic::stream_protocol;
using ProtocolAcceptor = asio::basic_socket_acceptor<Protocol>;
constexpr std::size_t kMaxPendingFrames = 1024; // loop-to-io hand-off bound

// A Unix socket path left by a dead daemon is removed; one a live daemon answers on is not.
void claimUnixPath(const std::string& path) {
    std::error_code ec;
    if (!std::filesystem::exists(std::filesystem::symlink_status(path, ec)))
        return;
    if (!std::filesystem::is_socket(std::filesystem::symlink_status(path, ec)))
        throw std::runtime_error("listen unix:" + path + ": the path exists and is not a socket");
    asio::io_context probe_io;
    asio::local::stream_protocol::socket probe(probe_io);
    probe.connect(asio::local::stream_protocol::endpoint(path), ec);
    if (!ec)
        throw std::runtime_error("listen unix:" + path + ": another server is answering there");
    std::filesystem::remove(path, ec);
}

} // namespace

class Server::Impl final : public SessionContext {
public:
    Impl(ServerConfig config, DaemonHooks& hooks)
        : config_(std::move(config))
        , hooks_(hooks) {
        pending_.reserve(kMaxPendingFrames);
        draining_.reserve(kMaxPendingFrames);
    }

    // ------------------------------------------------ SessionContext
    const ServerConfig& config() const override { return config_; }
    DaemonHooks& hooks() override { return hooks_; }
    void offload(std::function<void()> work) override { asio::post(worker_, std::move(work)); }
    void sessionEnded(Session& session, DisconnectReason reason) override {
        serverLog().info("client {} ({}) disconnected: {}", session.id(), session.peer(),
                         reasonName(reason));
        {
            std::lock_guard lock(stats_mutex_);
            ++disconnects_[std::string(reasonName(reason))];
        }
        sessions_.remove(session);
        clients_ = sessions_.size();
    }
    void countSent(std::uint64_t frames, std::uint64_t bytes) override {
        frames_sent_ += frames;
        bytes_sent_ += bytes;
    }
    void countDropped(std::uint64_t frames) override { frames_dropped_ += frames; }
    void countConflated() override { ++frames_conflated_; }
    void countControlRefused() override { ++control_refused_; }
    ServerStats stats() const override {
        ServerStats s;
        s.clients = clients_;
        s.frames_published = frames_published_;
        s.frames_sent = frames_sent_;
        s.frames_dropped = frames_dropped_;
        s.frames_conflated = frames_conflated_;
        s.bytes_sent = bytes_sent_;
        s.control_refused = control_refused_;
        s.accepted = accepted_;
        std::lock_guard lock(stats_mutex_);
        s.disconnects = disconnects_;
        return s;
    }

    // ------------------------------------------------ lifecycle
    void start() {
        for (const auto& ep : config_.listen)
            bind(ep);
        for (auto& a : acceptors_)
            accept(a);
        thread_ = std::thread([this] {
            try {
                io_.run();
            } catch (const std::exception& e) {
                serverLog().critical("io thread stopped: {}", e.what());
            }
        });
        started_ = true;
    }

    void stop() {
        if (!started_ || stopped_)
            return;
        stopped_ = true;
        asio::post(io_, [this] {
            for (auto& a : acceptors_) {
                std::error_code ignored;
                a.acceptor.close(ignored);
            }
            sessions_.goodbyeAll(v1::GOODBYE_REASON_SHUTDOWN, "daemon stopping",
                                 DisconnectReason::Shutdown);
        });
        // Give Goodbyes a moment to leave, then stop regardless of slow peers.
        asio::steady_timer grace(io_);
        std::promise<void> done;
        asio::post(io_, [&] {
            grace.expires_after(std::chrono::milliseconds(200));
            grace.async_wait([&](std::error_code) {
                sessions_.closeAll(DisconnectReason::Shutdown);
                work_.reset();
                io_.stop();
                done.set_value();
            });
        });
        done.get_future().wait();
        thread_.join();
        worker_.join();
        for (const auto& ep : bound_) {
            if (ep.kind == Endpoint::Unix) {
                std::error_code ignored;
                std::filesystem::remove(ep.path, ignored);
            }
        }
    }

    void publish(std::shared_ptr<const v1::Frame> frame) {
        ++frames_published_;
        bool post = false;
        {
            std::lock_guard lock(pending_mutex_);
            if (pending_.size() >= kMaxPendingFrames) {
                // The io thread is far behind: losing the oldest keeps the loop free.
                pending_.erase(pending_.begin());
                ++frames_dropped_;
            }
            pending_.push_back(std::move(frame));
            post = !drain_posted_;
            drain_posted_ = true;
        }
        if (post)
            asio::post(io_, [this] { drain(); });
    }

    void publishEvent(const v1::Event& event) {
        v1::ServerMessage m;
        *m.mutable_event() = event;
        auto bytes = encodeServerMessage(m);
        asio::post(io_, [this, bytes = std::move(bytes)] { sessions_.fanOut(bytes); });
    }

    std::vector<Endpoint> boundEndpoints() const { return bound_; }

    ~Impl() override {
        if (started_ && !stopped_)
            stop();
    }

private:
    struct Acceptor {
        ProtocolAcceptor acceptor;
        Endpoint endpoint;
    };

    void drain() {
        {
            std::lock_guard lock(pending_mutex_);
            draining_.swap(pending_);
            drain_posted_ = false;
        }
        for (const auto& f : draining_)
            sessions_.fanOutFrame(*f);
        draining_.clear();
    }

    void bind(const Endpoint& ep) {
        try {
            Protocol::endpoint generic;
            Endpoint actual = ep;
            if (ep.kind == Endpoint::Tcp) {
                asio::ip::tcp::resolver resolver(io_);
                auto results = resolver.resolve(ep.host, std::to_string(ep.port),
                                                asio::ip::tcp::resolver::passive);
                generic = Protocol::endpoint(results.begin()->endpoint());
            } else {
                claimUnixPath(ep.path);
                generic = Protocol::endpoint(asio::local::stream_protocol::endpoint(ep.path));
            }
            ProtocolAcceptor acceptor(io_);
            acceptor.open(generic.protocol());
            if (ep.kind == Endpoint::Tcp)
                acceptor.set_option(asio::socket_base::reuse_address(true));
            acceptor.bind(generic);
            acceptor.listen();
            if (ep.kind == Endpoint::Tcp) {
                sockaddr_storage ss{};
                socklen_t len = sizeof(ss);
                getsockname(acceptor.native_handle(), reinterpret_cast<sockaddr*>(&ss), &len);
                if (ss.ss_family == AF_INET)
                    actual.port = ntohs(reinterpret_cast<sockaddr_in*>(&ss)->sin_port);
                else if (ss.ss_family == AF_INET6)
                    actual.port = ntohs(reinterpret_cast<sockaddr_in6*>(&ss)->sin6_port);
            }
            serverLog().info("listening on {}", actual.toString());
            bound_.push_back(actual);
            acceptors_.push_back(Acceptor{std::move(acceptor), actual});
        } catch (const std::system_error& e) {
            throw std::runtime_error("listen " + ep.toString() + ": " + e.code().message());
        }
    }

    void accept(Acceptor& a) {
        a.acceptor.async_accept([this, &a](std::error_code ec, Protocol::socket socket) {
            if (ec == asio::error::operation_aborted || stopped_)
                return;
            if (ec) {
                // Out of descriptors and the like: say so, pause, keep serving.
                serverLog().error("accept on {}: {}", a.endpoint.toString(), ec.message());
                auto timer =
                    std::make_shared<asio::steady_timer>(io_, std::chrono::milliseconds(100));
                timer->async_wait([this, &a, timer](std::error_code) { accept(a); });
                return;
            }
            onAccepted(a, std::move(socket));
            accept(a);
        });
    }

    void onAccepted(const Acceptor& a, Protocol::socket socket) {
        const bool unix_peer = a.endpoint.kind == Endpoint::Unix;
        std::string peer = a.endpoint.toString();
        if (!unix_peer) {
            int one = 1;
            setsockopt(socket.native_handle(), IPPROTO_TCP, TCP_NODELAY, &one, sizeof(one));
            sockaddr_storage ss{};
            socklen_t len = sizeof(ss);
            if (getpeername(socket.native_handle(), reinterpret_cast<sockaddr*>(&ss), &len) == 0 &&
                ss.ss_family == AF_INET) {
                const auto* in = reinterpret_cast<sockaddr_in*>(&ss);
                peer = asio::ip::address_v4(ntohl(in->sin_addr.s_addr)).to_string() + ":" +
                       std::to_string(ntohs(in->sin_port));
            }
        }
        ++accepted_;
        auto session =
            std::make_shared<Session>(std::move(socket), *this, next_id_++, unix_peer, peer);
        sessions_.add(session);
        clients_ = sessions_.size();
        serverLog().info("client {} connected from {}", session->id(), peer);
        session->start();
        if (sessions_.size() > config_.max_clients)
            session->goodbye(v1::GOODBYE_REASON_SERVER_FULL,
                             "server full (" + std::to_string(config_.max_clients) + " clients)",
                             DisconnectReason::ServerFull);
    }

    ServerConfig config_;
    DaemonHooks& hooks_;
    asio::io_context io_;
    asio::executor_work_guard<asio::io_context::executor_type> work_{io_.get_executor()};
    asio::thread_pool worker_{1};
    std::thread thread_;
    std::list<Acceptor> acceptors_;
    std::vector<Endpoint> bound_;
    SessionManager sessions_;
    std::uint64_t next_id_ = 1;
    bool started_ = false;
    std::atomic<bool> stopped_{false};

    std::mutex pending_mutex_;
    std::vector<std::shared_ptr<const v1::Frame>> pending_;
    std::vector<std::shared_ptr<const v1::Frame>> draining_;
    bool drain_posted_ = false;

    std::atomic<std::size_t> clients_{0};
    std::atomic<std::uint64_t> frames_published_{0}, frames_sent_{0}, frames_dropped_{0},
        frames_conflated_{0}, bytes_sent_{0}, control_refused_{0}, accepted_{0};
    mutable std::mutex stats_mutex_;
    std::map<std::string, std::uint64_t> disconnects_;
};

Server::Server(ServerConfig config, DaemonHooks& hooks)
    : impl_(std::make_unique<Impl>(std::move(config), hooks)) {}
Server::~Server() = default;
void Server::start() {
    impl_->start();
}
void Server::stop() {
    impl_->stop();
}
void Server::publish(std::shared_ptr<const v1::Frame> frame) {
    impl_->publish(std::move(frame));
}
void Server::publishEvent(const v1::Event& event) {
    impl_->publishEvent(event);
}
ServerStats Server::stats() const {
    return impl_->stats();
}
std::vector<Endpoint> Server::boundEndpoints() const {
    return impl_->boundEndpoints();
}

} // namespace handd::server
