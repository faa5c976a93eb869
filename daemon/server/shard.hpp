// One io thread and the sessions it owns, with the loop-to-io hand-off of frames.
#pragma once

#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <asio.hpp>

#include "daemon/server/send_batch.hpp"
#include "daemon/server/session_context.hpp"
#include "daemon/server/session_manager.hpp"
#include "daemon/server/write_timing.hpp"

namespace handd::server {

// Sessions are spread over the shards, so the writes of one tick run on several cores at
// once; every shard takes each frame's encodings from the server's FrameEncodings, so a
// subset is encoded once per tick whichever shard needs it first.
class Shard final : public SessionContext {
public:
    static constexpr std::size_t kMaxPendingFrames = 1024; // loop-to-io hand-off bound
    // Frames fanned out by one io handler: between two such steps the thread's other work
    // (reads, replies, timers) runs, so a thread that fell behind still answers a handctl
    // within a step (tens of ms) rather than after the whole backlog.
    static constexpr std::size_t kDrainStep = 16;

    Shard(ServerState& state, int index);

    // ---- SessionContext (the shard's own thread)
    std::uint64_t streamFrom() override;
    void wakeForFrames() override;
    bool groupsRates() const override { return groups_rates_; }
    void sessionEnded(Session& session, DisconnectReason reason) override;
    const wire::ObjectMirror& objects() const override { return objects_; }

    // ---- the shard's own thread
    // A session the acceptor admitted, or refused (`refusal`, told in a Goodbye).
    void adopt(std::shared_ptr<Session> session, std::optional<std::string> refusal);
    // The daemon stopping: the frames and events the loop handed over are fanned out, then
    // each session says Goodbye after the frames it has queued.
    void goodbyeAll();
    void closeAll();
    SessionManager::Speaking speaking() const { return sessions_.speaking(); }

    // ---- the loop thread
    // A fixed ring (no allocation on the loop thread). When the io thread is a whole ring
    // behind, the oldest frame goes: each EVERY_FRAME session sees the gap in the seqs it is
    // offered and tells its client (EveryFrameQueue::offer). A frame older than every
    // session's wantsFrameAt does not wake the io thread: it stays in the ring alone, the
    // newest, replaced by the next (the sweep offers it should no tick follow). `publication`:
    // the server's number for this frame, the key of its shared encodings. The caller has
    // applied the frame to the server's newest objects and holds their mutex (Server::publish),
    // so that the io thread's mirror can catch up when a frame it never took was let go
    // (docs/protocol.md, Object deltas).
    void publish(const std::shared_ptr<const v1::Frame>& frame, std::uint64_t publication);
    // An event (any thread), to every streaming session. It goes through the same hand-off
    // as the frames, after those published before it and before those published after it:
    // a client reads a SceneChanged before any frame of the new scene, even when the io
    // thread is a few frames behind.
    void publishMessage(wire::SharedBytes bytes);

    // ---- lifecycle (the server's thread)
    void run(); // starts the io thread
    void finish();
    void join();

    const SendBatch& batch() const { return batch_; }
    const WriteTiming& writeTiming() const { return write_timing_; }
    asio::io_context io;

private:
    struct Pending {
        std::shared_ptr<const v1::Frame> frame; // null: `message`, an event
        std::uint64_t publication = 0;
        wire::SharedBytes message;
    };
    // An event waiting behind the frames published before it (frames_in_ once they are out).
    struct PendingMessage {
        std::uint64_t after_frames = 0;
        wire::SharedBytes bytes;
    };
    Pending takeOldest();  // under pending_mutex_
    void catchUpObjects(); // under the newest objects' mutex, then pending_mutex_
    void drain();
    void sweep();        // every LatestFrame::kRetry: the held LATEST frames looked at again
    void updateWakeAt(); // after a pass over the sessions: wake_at_, groups_rates_

    int index_;
    asio::executor_work_guard<asio::io_context::executor_type> work_{io.get_executor()};
    std::thread thread_;
    SessionManager sessions_;
    SendBatch batch_;
    WriteTiming write_timing_; // this io thread's only
    mutable std::mutex pending_mutex_;
    std::vector<Pending> pending_; // ring of kMaxPendingFrames
    std::size_t pending_head_ = 0, pending_count_ = 0;
    std::uint64_t handoff_lost_ = 0;  // since the last drain step, for the log
    std::uint64_t published_seq_ = 0; // the newest frame given to publish()
    // Whether a frame was let go from the ring before the io thread took it (skipped, or lost
    // to a full ring; under pending_mutex_): then objects_ is behind, and the next drain
    // catches it up from the server's newest objects, keeping only the newest frame of the
    // ring (the one they are at).
    bool objects_behind_ = false;
    // The io thread's: the objects as of the last frame it took, the frame being fanned out.
    wire::ObjectMirror objects_;
    std::uint64_t frames_in_ = 0; // frames taken out of the ring (fanned out or lost)
    std::deque<PendingMessage> messages_;
    // Frames of an earlier tick wake nobody: the earliest Session::wantsFrameAt of this
    // shard's sessions, as of the last pass over them (kNoFrameWanted: none streaming).
    std::int64_t wake_at_ = Session::kNoFrameWanted;
    bool groups_rates_ = true; // the io thread's own: no session wants every frame
    std::vector<Pending> draining_;
    bool drain_posted_ = false;
    asio::steady_timer sweep_timer_{io};
};

} // namespace handd::server
