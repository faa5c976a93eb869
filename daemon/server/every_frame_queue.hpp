// An EVERY_FRAME session's frames: a queue bounded by frames and bytes, and what it lost.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>
#include <utility>

#include "daemon/server/frame_budget.hpp"
#include "wire/framing.hpp"

namespace handd::server {

// Pure (no socket, no clock of its own: times are given). The queue is bounded by its own
// frame count, by the session's bytes (the account's held(), in-flight frames included) and by
// the shared budget; on overflow the oldest frames go. Every frame lost, to overflow or to a gap
// in the seqs offered, is counted for the client's next FramesDropped report.
//
// Chained (a session of object deltas: each frame lists the objects changed since the one
// queued before it), a frame queued is never dropped, since the next depends on it: on
// overflow the frame offered is lost instead, the session's next frame is written since the
// last one queued (lastQueuedSeq), and the loss is reported once the frames before it went.
class EveryFrameQueue {
public:
    using Clock = std::chrono::steady_clock;
    // No loss for this long ends a losing spell: longer than a loop's stall on a busy machine.
    static constexpr Clock::duration kCaughtUpAfter = std::chrono::milliseconds(250);

    struct Loss {
        std::uint64_t count = 0, first_seq = 0, last_seq = 0;
    };

    EveryFrameQueue(FrameAccount& account, std::size_t max_frames, std::size_t max_bytes,
                    std::uint32_t decimation, bool chained = false);
    ~EveryFrameQueue() { clear(); }
    EveryFrameQueue(const EveryFrameQueue&) = delete;
    EveryFrameQueue& operator=(const EveryFrameQueue&) = delete;

    // Every frame published after `published_seq` is owed: the mark, on the decimation grid.
    void startAt(std::uint64_t published_seq);
    // Queues frame `seq` (on the session's grid), making room by dropping the oldest. Returns
    // how many frames this offer lost (a gap since the last offered seq, overflow, or the
    // frame itself when even an empty queue cannot charge it), for the server's count.
    std::uint64_t offer(std::uint64_t seq, wire::SharedBytes bytes, Clock::time_point now);
    // In a spell of losses longer than `timeout`: a slow consumer.
    bool losingLongerThan(Clock::duration timeout, Clock::time_point now) const {
        return losing_since_ && now - *losing_since_ > timeout;
    }

    // The seq of the newest frame that went into the queue (0: none yet).
    std::uint64_t lastQueuedSeq() const { return last_queued_seq_; }
    bool empty() const { return frames_.empty(); }
    std::size_t size() const { return frames_.size(); }
    // Frames lost that the client has not been told of yet (takeLoss).
    bool lossPending() const { return lost_.count != 0; }
    // The oldest frame, out of the queue; its bytes stay charged to the account (in flight)
    // until the writer releases them.
    wire::SharedBytes pop();
    // What was lost since the last call, if anything; the record starts afresh.
    std::optional<Loss> takeLoss();
    // Everything queued goes, its charge with it (not a loss: the session is ending).
    void clear();

private:
    void dropOldest(Clock::time_point now);
    void lose(std::uint64_t seq, Clock::time_point now);
    void noteLost(std::uint64_t first, std::uint64_t last, std::uint64_t count);

    FrameAccount& account_;
    std::size_t max_frames_, max_bytes_;
    std::uint64_t decimation_;
    bool chained_;
    std::uint64_t last_queued_seq_ = 0;
    std::deque<std::pair<std::uint64_t, wire::SharedBytes>> frames_;
    Loss lost_;
    std::uint64_t lost_in_offer_ = 0;
    // The newest seq on the session's grid that it was offered, or that was published before
    // it started streaming: a gap after it is a loss to report.
    std::uint64_t last_offered_seq_ = 0;
    // The start of the current losing spell (losses less than kCaughtUpAfter apart) and its
    // latest loss.
    std::optional<Clock::time_point> losing_since_;
    Clock::time_point last_loss_{};
};

} // namespace handd::server
