// A LATEST session's one waiting frame, and the gates that hold it back (pure: no socket).
#pragma once

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>

#include "daemon/server/frame_budget.hpp"
#include "daemon/server/rate_schedule.hpp"
#include "handd/v1/handd.pb.h"
#include "pacing/queue_watch.hpp"
#include "wire/framing.hpp"

namespace handd::server {

// Newest replaces: a frame offered replaces the one waiting, which counts as conflated when
// it was due. A frame waits unencoded (the frame itself, shared with the loop's pool), so a
// frame that is not due costs no encoding; it is encoded only once the gate lets it go. The
// gates, in order: the paced FrameRead (once `window` frames are written and unread, none
// until the client says it read one), max_rate_hz (RateSchedule), and the kernel's queue
// (nothing the session was sent before still waits there; the session asks the socket, given
// as `kernel_busy`).
//
// The paced window is one frame, unless the link's round trip is long against the frame
// interval: then up to 1 + round trip x rate frames (setLinkDelay), so that a far link that
// drains fast still gets its asked rate; but no more than the frames' own loop times say
// the link carries without a queue (QueueWatch), so a slow one keeps one frame on its way:
// the newest the link could carry.
class LatestFrame {
public:
    // How often the shard looks at every held frame again (Session::lookAgain), should no
    // tick come meanwhile (a paused daemon): a frame is never left unsent for good.
    static constexpr std::chrono::milliseconds kRetry{100};
    static constexpr std::int64_t kRetryNs = std::chrono::nanoseconds(kRetry).count();
    // Frames a paced session may have written and unread, at most (a 130 ms round trip at
    // 60 Hz); the rate of an unlimited session, for its window.
    static constexpr std::uint32_t kMaxWindow = 8;
    static constexpr double kUnlimitedRateHz = 1000.0;

    enum class Verdict {
        Write, // the waiting frame goes now
        Wait,  // not due, or the kernel still holds bytes: looked at again next tick or sweep
        Hold,  // paced: not before the client's FrameRead (no retry)
    };

    LatestFrame(FrameAccount& account, double max_rate_hz, std::uint64_t session_id, bool paced);
    ~LatestFrame() { clear(); }
    LatestFrame(const LatestFrame&) = delete;
    LatestFrame& operator=(const LatestFrame&) = delete;

    // `frame` replaces the waiting one. True when the one replaced was due: conflated.
    bool replace(std::shared_ptr<const v1::Frame> frame);
    // Whether the waiting frame may go now. `retry_now_ns`: the retry timer fired, and this
    // is CLOCK_MONOTONIC now; a frame not due by its tick becomes due by the clock when no
    // tick came for half the retry time (it is the last there is). `kernel_busy()` is asked
    // only when everything else lets the frame go. Once Write, the frame stays cleared
    // until taken or replaced.
    template <typename KernelBusy>
    Verdict gate(std::optional<std::int64_t> retry_now_ns, KernelBusy&& kernel_busy) {
        if (cleared_)
            return Verdict::Write;
        if (!due_ && retry_now_ns)
            due_ = *retry_now_ns - tick_ns_ >= kRetryNs / 2 && schedule_.due(*retry_now_ns);
        if (awaitingRead())
            return Verdict::Hold;
        if (!due_ || kernel_busy())
            return Verdict::Wait;
        cleared_ = true;
        return Verdict::Write;
    }

    bool holding() const { return frame_ != nullptr || bytes_ != nullptr; }
    bool encoded() const { return bytes_ != nullptr; }
    // The waiting frame (holding() and not yet encoded).
    const v1::Frame& frame() const { return *frame_; }
    std::uint64_t seq() const { return seq_; }
    // The waiting frame's bytes, charged to the account. False when the budget is spent:
    // then nothing waits (the renderer skips this frame).
    bool attach(wire::SharedBytes bytes);
    // The waiting frame (encoded, cleared) leaves for the socket; its bytes stay charged
    // until the writer releases them. The schedule moves on (`grouped`: on its grouped grid,
    // RateSchedule); paced, the next waits for the client's FrameRead of this one. `now_ns`
    // (CLOCK_MONOTONIC, or kNoTime) times the write for the queue watch (timesReads()).
    static constexpr std::int64_t kNoTime = -1;
    wire::SharedBytes take(bool grouped, std::int64_t now_ns = kNoTime);
    bool rateLimited() const { return schedule_.limited(); }
    // The client's FrameRead of `seq`: reading the frame written last (or claiming a later
    // one) opens the paced gate. True when a frame waits (it goes with the next tick, or the
    // next look again without one).
    // `now_ns` (CLOCK_MONOTONIC, or kNoTime): when it came, for the queue watch.
    bool frameRead(std::uint64_t seq, std::int64_t now_ns = kNoTime);
    bool awaitingRead() const { return paced_ && unread_count_ >= window(); }
    // The link's round trip (TCP's minimum RTT; 0: none known, a Unix socket): the paced
    // window may be up to 1 + floor(rtt x rate), at most kMaxWindow.
    void setLinkDelay(std::int64_t round_trip_ns);
    // The window: what the round trip allows, and no more than the queue watch's limit.
    std::uint32_t window() const { return std::min(window_, watch_.limit()); }
    // Whether writes and reads are worth timing: paced, with room for more than one frame.
    bool timesReads() const { return paced_ && window_ > 1; }
    const pacing::QueueWatch& queueWatch() const { return watch_; }
    // The earliest tick time of a frame that matters to this session: the schedule's next due
    // time (0 before the first frame), any frame (0) without a rate. It moves on only when a
    // frame is taken, so while a due frame waits every newer frame matters (it replaces the
    // waiting one: conflated, and the kernel is asked again); paced, the frames due while the
    // client has not read are wanted too, to be counted conflated.
    std::int64_t wantsFrameAt() const { return schedule_.limited() ? schedule_.nextDueNs() : 0; }
    // The shard's sweep looks at the held frame (`now_ns`: CLOCK_MONOTONIC): true once a
    // frame has been due at every look for `grace_ns` and none was written, held by the
    // kernel's queue or the paced gate alike. A client that reads, however slowly, gets a
    // frame written now and then; a paused renderer is kept within the grace.
    bool unreadFor(std::int64_t now_ns, std::int64_t grace_ns) {
        if (!holding() || !due_) {
            unread_since_ns_ = 0;
            return false;
        }
        if (unread_since_ns_ == 0) {
            unread_since_ns_ = now_ns;
            return false;
        }
        return now_ns - unread_since_ns_ >= grace_ns;
    }
    // Nothing waits any more; its charge goes back.
    void clear();

private:
    FrameAccount& account_;
    RateSchedule schedule_;
    bool paced_;
    std::shared_ptr<const v1::Frame> frame_;
    wire::SharedBytes bytes_;
    std::uint64_t seq_ = 0;
    std::int64_t tick_ns_ = 0;
    bool due_ = false;                 // by the schedule; only a due frame counts as conflated
    std::int64_t unread_since_ns_ = 0; // the first look that found a due frame held
    bool cleared_ = false;             // the gate said Write for this frame
    double rate_hz_;                   // max_rate_hz, or kUnlimitedRateHz
    // Paced: the seqs of the frames written and not yet read, oldest first.
    std::uint32_t window_ = 1;
    struct Unread {
        std::uint64_t seq = 0;
        std::int64_t written_ns = kNoTime;
        std::uint32_t ahead = 0;  // frames unread when it was written
        std::uint32_t window = 1; // the window it was written under
    };
    std::array<Unread, kMaxWindow> unread_{};
    std::uint32_t unread_count_ = 0;
    pacing::QueueWatch watch_;
};

} // namespace handd::server
