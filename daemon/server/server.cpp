// The server: its shards and acceptors put together, the loop's publications, stats.
#include "daemon/server/server.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <future>
#include <limits>
#include <mutex>
#include <optional>
#include <thread>
#include <utility>

#include <sys/socket.h>

#include "daemon/log/log.hpp"
#include "daemon/server/acceptors.hpp"
#include "daemon/server/peer_key.hpp"
#include "daemon/server/server_state.hpp"
#include "daemon/server/session.hpp"
#include "daemon/server/shard.hpp"
#include "daemon/server/tls_context.hpp"
#include "os/clock.hpp"

namespace handd::server {

class Server::Impl {
public:
    Impl(ServerConfig config, DaemonHooks hooks)
        : state_(std::move(config), std::move(hooks)) {
        const int n = std::max(1, state_.config.io_threads);
        for (int i = 0; i < n; ++i)
            shards_.push_back(std::make_unique<Shard>(state_, i));
        // Accepting runs on the first shard's thread.
        acceptors_.emplace(shards_.front()->io, state_.config,
                           [this](Acceptors::Protocol::socket socket, const wire::Endpoint& on) {
                               place(std::move(socket), on);
                           });
    }

    ~Impl() {
        if (started_ && !stopped_)
            stop();
    }

    ServerStats stats() const {
        ServerStats s = state_.stats();
        // The slowest shard's: a tick's frame has reached every client once all shards wrote.
        const std::int64_t now = os::monotonicNs();
        for (const auto& shard : shards_) {
            const auto w = shard->writeTiming().last(now);
            if (w.frames == 0)
                continue;
            s.written_frames += w.frames;
            s.written_p99_ns = std::max(s.written_p99_ns, w.p99_ns);
            s.written_max_ns = std::max(s.written_max_ns, w.max_ns);
        }
        return s;
    }

    void start() {
        const SendBatch& batch = shards_.front()->batch();
        state_.counters.io_uring_writes =
            std::all_of(shards_.begin(), shards_.end(), [](const auto& s) {
                return s->batch().backend() == SendBatch::Backend::IoUring;
            });
        if (batch.backend() == SendBatch::Backend::IoUring)
            log::server().info("frame writes: one io_uring submission per tick and io thread");
        else if (state_.config.io_uring)
            log::server().warn("frame writes: one sendmsg per client ({}); io_uring would cost "
                               "less CPU",
                               batch.fallbackReason());
        else
            log::server().info("frame writes: one sendmsg per client (io_uring off in config)");
        const auto& c = state_.config;
        if (std::any_of(c.listen.begin(), c.listen.end(), [](const auto& ep) { return ep.tls; })) {
            // daemon/app refuses this as a configuration error, naming the file and its keys.
            if (!c.tls)
                throw std::runtime_error("a tls:// listen endpoint needs server.tls_cert and "
                                         "server.tls_key");
            tls_ = c.tls;
        }
        for (const auto& ep : state_.config.listen)
            acceptors_->bind(ep);
        for (const auto& listener : state_.config.inherited)
            acceptors_->adopt(listener);
        acceptors_->start();
        for (auto& shard : shards_)
            shard->run();
        started_ = true;
    }

    void stop() {
        if (!started_ || stopped_)
            return;
        stopped_ = true;
        acceptors_->stopAccepting();
        asio::post(shards_.front()->io, [this] { acceptors_->close(); });
        for (auto& shard : shards_)
            asio::post(shard->io, [&shard] { shard->goodbyeAll(); });
        awaitGoodbyes();
        for (auto& shard : shards_) {
            std::promise<void> done;
            asio::post(shard->io, [&] {
                shard->closeAll();
                shard->finish();
                done.set_value();
            });
            done.get_future().wait();
            shard->join();
        }
        state_.worker.join();
        state_.welcomes.stop();
        acceptors_->removePaths();
    }

    void publish(std::shared_ptr<const v1::Frame> frame) {
        const std::uint64_t publication = ++state_.counters.frames_published;
        std::unique_lock lock(state_.newest.mutex);
        state_.newest.objects.applyHeld(frame); // a new scene's objects encoded off the loop
        for (auto& shard : shards_)
            shard->publish(frame, publication);
    }

    void publishEvent(const v1::Event& event) {
        v1::ServerMessage m;
        *m.mutable_event() = event;
        publishEncoded(encodeServerMessage(m));
    }

    void publishEncoded(wire::SharedBytes bytes) {
        for (auto& shard : shards_)
            shard->publishMessage(bytes);
    }

    std::vector<wire::Endpoint> boundEndpoints() const { return acceptors_->bound(); }

    void setTokens(std::string auth, std::string read) {
        state_.tokens.set({std::move(auth), std::move(read)});
    }

    bool setTls(std::shared_ptr<TlsContext> tls) {
        std::lock_guard lock(tls_mutex_);
        if (!tls_ || !tls)
            return false; // no tls:// listener: nothing would use it
        tls_ = std::move(tls);
        return true;
    }

private:
    // Until every session has written its Goodbye, after the frames it had queued (a logger
    // gets its stream to the end), as long as the queued frames keep leaving: at most
    // kStopStall without one leaving, kStopDrain in all; then, for at most kStopLinger more,
    // until their peers have closed, so that no reset destroys what is still in flight. What
    // a session could not send in time is logged, counted by frame.
    void awaitGoodbyes() {
        using namespace std::chrono_literals;
        const auto start = std::chrono::steady_clock::now();
        auto moved = start;
        std::size_t queued_before = std::numeric_limits<std::size_t>::max();
        SessionManager::Speaking left;
        bool drained = false;
        auto drained_at = start;
        while (true) {
            left = {};
            for (auto& shard : shards_) {
                std::promise<SessionManager::Speaking> p;
                asio::post(shard->io, [&] { p.set_value(shard->speaking()); });
                const auto s = p.get_future().get();
                left.sessions += s.sessions;
                left.frames_queued += s.frames_queued;
                left.open += s.open;
            }
            const auto now = std::chrono::steady_clock::now();
            if (left.frames_queued < queued_before)
                moved = now;
            queued_before = left.frames_queued;
            if (!drained &&
                (left.sessions == 0 || now - moved >= kStopStall || now - start >= kStopDrain)) {
                drained = true;
                drained_at = now;
                if (left.sessions > 0)
                    log::server().warn(
                        "stopping: {} clients had not taken their last {} frames after {} ms; "
                        "closed without them",
                        left.sessions, left.frames_queued,
                        std::chrono::duration_cast<std::chrono::milliseconds>(now - start).count());
            }
            if (drained && (left.open == 0 || now - drained_at >= kStopLinger))
                return;
            std::this_thread::sleep_for(5ms);
        }
    }
    static constexpr std::chrono::milliseconds kStopStall{500};
    static constexpr std::chrono::milliseconds kStopDrain{5000};
    static constexpr std::chrono::milliseconds kStopLinger{200};

    // A new connection: round robin over the shards, its socket moved to its shard's
    // io_context, the session adopted there.
    void place(Acceptors::Protocol::socket socket, const wire::Endpoint& on) {
        const bool unix_peer = on.kind == wire::Endpoint::Unix;
        std::string peer = on.toString();
        PeerKey key = peerKey(socket.native_handle(), unix_peer, peer);
        ++state_.counters.accepted;
        Shard& shard = *shards_[next_shard_++ % shards_.size()];
        std::error_code ec;
        const Acceptors::Protocol protocol = socket.local_endpoint(ec).protocol();
        Acceptors::Protocol::socket moved(shard.io);
        if (!ec) {
            const auto handle = socket.release(ec);
            if (!ec)
                moved.assign(protocol, handle, ec);
        }
        if (ec) {
            log::server().error("client from {}: {}", peer, ec.message());
            return;
        }
        // Admitted here, before a session is made: a refusal beyond the few that may be told
        // why costs no descriptor past this call (docs/protocol.md, Limits).
        auto refusal = state_.admission.admit(key);
        if (refusal && !state_.admission.startRefusal())
            return closeUnanswered(moved, peer, *refusal);
        std::shared_ptr<TlsContext> tls;
        if (on.tls) {
            std::lock_guard lock(tls_mutex_);
            tls = tls_;
        }
        auto session = std::make_shared<Session>(std::move(moved), shard, next_id_++,
                                                 std::move(key), peer, std::move(tls));
        if (refusal)
            session->setRefusing();
        else
            session->setAdmitted();
        asio::post(shard.io, [&shard, session, refusal = std::move(refusal)]() mutable {
            shard.adopt(session, std::move(refusal));
        });
    }

    // A reset (SO_LINGER 0), not a FIN: nothing of it waits in the kernel either.
    void closeUnanswered(Acceptors::Protocol::socket& socket, const std::string& peer,
                         const std::string& refusal) {
        ::linger now{1, 0};
        ::setsockopt(socket.native_handle(), SOL_SOCKET, SO_LINGER, &now, sizeof(now));
        std::error_code ignored;
        socket.close(ignored);
        state_.countDisconnect(DisconnectReason::RefusedUnanswered);
        log::server().info("connection from {} closed unanswered: {}, and {} refusals already "
                           "being told",
                           peer, refusal, kMaxRefusing);
    }

    ServerState state_;
    // With a tls:// endpoint: the context new sessions handshake with (setTls replaces it; a
    // session keeps the one it was made with). Read on the accepting thread, set by a reload.
    std::mutex tls_mutex_;
    std::shared_ptr<TlsContext> tls_;
    std::vector<std::unique_ptr<Shard>> shards_;
    std::optional<Acceptors> acceptors_;
    std::uint64_t next_id_ = 1;
    std::size_t next_shard_ = 0;
    bool started_ = false;
    std::atomic<bool> stopped_{false};
};

Server::Server(ServerConfig config, DaemonHooks hooks)
    : impl_(std::make_unique<Impl>(std::move(config), std::move(hooks))) {}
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
void Server::publishEncoded(wire::SharedBytes bytes) {
    impl_->publishEncoded(std::move(bytes));
}
ServerStats Server::stats() const {
    return impl_->stats();
}
std::vector<wire::Endpoint> Server::boundEndpoints() const {
    return impl_->boundEndpoints();
}
void Server::setTokens(std::string auth_token, std::string read_token) {
    impl_->setTokens(std::move(auth_token), std::move(read_token));
}
bool Server::setTls(std::shared_ptr<TlsContext> tls) {
    return impl_->setTls(std::move(tls));
}

} // namespace handd::server
