// Whether a paced session's frames queue in its link, from when their FrameReads come back (pure).
#pragma once

#include <cstdint>
#include <limits>

namespace handd::pacing {

// The kernel's minimum RTT cannot tell a far link from a slow one: over a slow link it is a
// frame's own transmit time (a 6.3 kB frame in one segment takes 25 ms at 2 Mbit/s), or it
// comes from a handshake that waited behind another session's frames, and a window sized by it
// puts two to four frames in the link, each waiting for the ones before it. So the window the
// RTT allows is only a cap; the frames say whether it is kept. A frame's loop time (its write
// to the FrameRead that reads it) is its transmit time plus the path's round trip plus the
// queue before it. The least loop time of the last seconds is the link without a queue; a
// frame that was written behind others and came back more than a quarter of that (at least
// 8 ms) later waited for them (two such in a row: one late read alone is the host's or the
// peer's), and the link is what limits. It waited about one transmit time
// per frame ahead, so the link carries the least loop time over that many frames on their way
// without a queue: the limit goes down to that, one at the least and one fewer than before at
// the most. After a hold (10 s, doubled after each try that queued again, to 160 s: a try
// over a slow link costs a frame or two a transmit time older) the limit tries one frame
// more: the try ends at its first late read, back to the limit before it; kept while frames
// written at it come back without a queue, so a far link whose reads were merely late climbs
// back to its cap one frame per round trip.
class QueueWatch {
public:
    static constexpr std::int64_t kBasePeriodNs = 10'000'000'000; // the least loop time's memory
    static constexpr std::int64_t kFirstHoldNs = 10'000'000'000;
    static constexpr std::int64_t kMaxHoldNs = 160'000'000'000;
    static constexpr std::int64_t kMinSlackNs = 8'000'000;
    static constexpr std::uint32_t kUnlimited = std::numeric_limits<std::uint32_t>::max();

    // `first_limit`: kUnlimited, the cap alone until a queue is seen; or a limit to climb
    // from, so that the least loop time is learnt before any queue can stand in the link.
    explicit QueueWatch(std::uint32_t first_limit = kUnlimited)
        : limit_(first_limit) {}

    // A frame written at `written_ns` with `ahead` frames written and unread before it was
    // read at `now_ns`; `window`: the window it was written under (the cap and this limit),
    // `cap`: the window the link's round trip allows now.
    void read(std::int64_t written_ns, std::uint32_t ahead, std::uint32_t window, std::uint32_t cap,
              std::int64_t now_ns);
    // Frames the session may have unread, at most (kUnlimited: no queue seen).
    std::uint32_t limit() const { return limit_; }
    // The least loop time remembered (ns; 0 before the first read).
    std::int64_t baseNs() const { return base_ns_ == kNone ? 0 : base_ns_; }
    // Times the link was seen to queue.
    std::uint64_t queued() const { return queued_; }

private:
    static constexpr std::int64_t kNone = std::numeric_limits<std::int64_t>::max();

    std::uint32_t limit_;
    std::int64_t base_ns_ = kNone; // the least loop time, of this period and the one before
    std::int64_t period_min_ns_ = kNone;
    std::int64_t period_end_ns_ = 0;
    std::int64_t hold_ns_ = kFirstHoldNs;
    std::int64_t grow_at_ns_ = 0;
    bool trying_ = false; // the limit was raised and no frame written at it has come back yet
    std::uint32_t late_in_row_ = 0; // reads in a row that came back late behind others
    std::uint64_t queued_ = 0;
};

} // namespace handd::pacing
