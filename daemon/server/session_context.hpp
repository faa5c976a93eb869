// What a session needs from the server around it (kept abstract so sessions stay small).
#pragma once

#include <cstdint>
#include <functional>

#include "daemon/server/auth_backoff.hpp"
#include "daemon/server/disconnect_reason.hpp"
#include "daemon/server/frame_budget.hpp"
#include "daemon/server/server.hpp"

namespace handd::server {

class Session;

class SessionContext {
public:
    virtual ~SessionContext() = default;
    virtual const ServerConfig& config() const = 0;
    // Runs `work` off the io thread (daemon hooks may be slow), then `done` back on it.
    virtual void offload(std::function<void()> work) = 0;
    virtual DaemonHooks& hooks() = 0;
    virtual FrameBudget& budget() = 0;
    virtual AuthBackoff& authBackoff() = 0;
    virtual void sessionEnded(Session& session, DisconnectReason reason) = 0;
    virtual void countSent(std::uint64_t frames, std::uint64_t bytes) = 0;
    virtual void countDropped(std::uint64_t frames) = 0;
    virtual void countConflated() = 0;
    virtual void countDeferred() = 0;
    virtual void countControlRefused() = 0;
    virtual void countPingUnanswered() = 0;
    virtual ServerStats stats() const = 0;
    // The seq of the newest frame the loop has handed to this shard (0: none yet). Frames
    // after it are owed to a session that starts streaming now, lost ones included.
    virtual std::uint64_t publishedSeq() const = 0;
};

} // namespace handd::server
