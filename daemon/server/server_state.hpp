// What every shard and session of one server shares: configuration, the daemon's hooks, the
// limits, the frames' encodings, the worker for the hooks, the counters.
#pragma once

#include <atomic>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <shared_mutex>
#include <string>

#include <asio.hpp>

#include "daemon/server/admission.hpp"
#include "daemon/server/auth_backoff.hpp"
#include "daemon/server/disconnect_reason.hpp"
#include "daemon/server/frame_budget.hpp"
#include "daemon/server/frame_encoding.hpp"
#include "daemon/server/server.hpp"
#include "daemon/server/welcome_queue.hpp"
#include "wire/object_mirror.hpp"

namespace handd::server {

// Counted from every io thread (relaxed: figures for the status, no order with anything).
struct ServerCounters {
    std::atomic<std::size_t> clients{0};
    std::atomic<std::uint64_t> frames_published{0}, frames_sent{0}, frames_dropped{0},
        frames_conflated{0}, writes_deferred{0}, bytes_sent{0}, control_refused{0}, accepted{0},
        pings_unanswered{0}, frames_skipped{0}, scene_requests{0}, object_resyncs{0};
    std::atomic<bool> io_uring_writes{false}; // every shard's batch on io_uring
};

// The objects as of the newest frame published, applied once for every shard (a mirror per
// shard cost the loop a whole scene's serialisation per shard at each scene load), and a new
// scene held unencoded (ObjectMirror::applyHeld). A shard whose io thread let frames go
// catches its own mirror up from it, then encodes what it took outside the lock. The
// publisher holds `mutex` exclusively across the apply and every shard's hand-off, so whoever
// holds it finds each ring's newest frame applied here; the shards' catch-ups share it, and
// take it before their own pending mutex, never after.
struct NewestObjects {
    std::shared_mutex mutex;
    wire::ObjectMirror objects;
};

// The tokens sessions check, replaceable at run time (a reload rotates them): the io threads
// take a copy of the pointer under the mutex for each check, so a swap never tears a token.
struct Tokens {
    std::string auth, read;
};
class TokenStore {
public:
    explicit TokenStore(Tokens t)
        : tokens_(std::make_shared<const Tokens>(std::move(t))) {}
    std::shared_ptr<const Tokens> get() const {
        std::lock_guard lock(mutex_);
        return tokens_;
    }
    void set(Tokens t) {
        auto fresh = std::make_shared<const Tokens>(std::move(t));
        std::lock_guard lock(mutex_);
        tokens_ = std::move(fresh);
    }

private:
    mutable std::mutex mutex_;
    std::shared_ptr<const Tokens> tokens_;
};

class ServerState {
public:
    ServerState(ServerConfig c, DaemonHooks h)
        : config(std::move(c))
        , hooks(std::move(h))
        , admission(config)
        , budget(config.queued_bytes_budget)
        , backoff(config.auth_failures_free, config.auth_backoff)
        , tokens(Tokens{config.auth_token, config.read_token}) {}

    const ServerConfig config;
    const DaemonHooks hooks; // control on `worker`, welcome on `welcomes`: they may be slow
    Admission admission;
    FrameBudget budget;
    AuthBackoff backoff;
    FrameEncodings encodings;
    ServerCounters counters;
    NewestObjects newest;
    asio::thread_pool worker{1};
    WelcomeQueue welcomes; // not `worker`: a flood of Hellos would keep the Controls waiting
    TokenStore tokens;     // config's auth_token and read_token, as a reload last set them

    void countDisconnect(DisconnectReason reason) {
        std::lock_guard lock(disconnects_mutex_);
        ++disconnects_[std::string(reasonName(reason))];
    }
    // Everything but the write timing, which is the shards' (Server::stats adds it).
    ServerStats stats() const;

private:
    mutable std::mutex disconnects_mutex_;
    std::map<std::string, std::uint64_t> disconnects_;
};

} // namespace handd::server
