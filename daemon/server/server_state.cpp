// The server's shared state: its figures for the status.
#include "daemon/server/server_state.hpp"

#include "daemon/server/send_batch.hpp"

namespace handd::server {

ServerStats ServerState::stats() const {
    ServerStats s;
    const ServerCounters& c = counters;
    s.clients = c.clients;
    s.frames_published = c.frames_published;
    s.frames_sent = c.frames_sent;
    s.frames_dropped = c.frames_dropped;
    s.frames_conflated = c.frames_conflated;
    s.frames_encoded = encodings.made();
    s.frames_complete = encodings.completeMade();
    s.scene_requests = c.scene_requests;
    s.object_resyncs = c.object_resyncs;
    s.frames_skipped = c.frames_skipped;
    s.writes_deferred = c.writes_deferred;
    s.write_path =
        backendName(c.io_uring_writes ? SendBatch::Backend::IoUring : SendBatch::Backend::Sendmsg);
    s.bytes_sent = c.bytes_sent;
    s.control_refused = c.control_refused;
    s.accepted = c.accepted;
    s.pings_unanswered = c.pings_unanswered;
    s.queued_bytes = budget.used();
    s.queued_bytes_budget = budget.limit();
    std::lock_guard lock(disconnects_mutex_);
    s.disconnects = disconnects_;
    return s;
}

} // namespace handd::server
