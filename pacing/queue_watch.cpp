// A paced session's queue watch: the least loop time, the limit, its hold and its tries.
#include "pacing/queue_watch.hpp"

#include <algorithm>

namespace handd::pacing {

void QueueWatch::read(std::int64_t written_ns, std::uint32_t ahead, std::uint32_t window,
                      std::uint32_t cap, std::int64_t now_ns) {
    const std::int64_t loop = now_ns - written_ns;
    if (loop < 0)
        return;
    // Two periods remembered: a path that got longer is learnt within 20 s, and the least of
    // a period is never forgotten the moment it ends.
    if (now_ns >= period_end_ns_) {
        base_ns_ = period_min_ns_;
        period_min_ns_ = kNone;
        period_end_ns_ = now_ns + kBasePeriodNs;
    }
    period_min_ns_ = std::min(period_min_ns_, loop);
    base_ns_ = std::min(base_ns_, loop);
    const std::int64_t slack = std::max(base_ns_ / 4, kMinSlackNs);
    if (ahead > 0 && loop > base_ns_ + slack) {
        // Two in a row: one late read alone (a client or a gateway scheduled late, an ack
        // the peer delayed) is no queue; but one ends a try (over a slow link the frames of a
        // window too large are late every other one).
        if (!trying_ && ++late_in_row_ < 2)
            return;
        late_in_row_ = 0;
        ++queued_;
        // It waited about `ahead` transmit times: each took (loop - base) / ahead, and the
        // link without a queue carries base / that many frames on their way.
        const double fit =
            static_cast<double>(base_ns_) * ahead / static_cast<double>(loop - base_ns_);
        const std::uint32_t most = std::max<std::uint32_t>(1, window - 1);
        // A try that queued goes back to the limit before it, no further (one late ack during
        // a climb costs one frame of window, not the climb).
        if (trying_)
            limit_ = most;
        else
            limit_ = fit < 1 ? 1 : fit >= most ? most : static_cast<std::uint32_t>(fit);
        if (trying_)
            hold_ns_ = std::min(2 * hold_ns_, kMaxHoldNs);
        trying_ = false;
        grow_at_ns_ = now_ns + hold_ns_;
        return;
    }
    late_in_row_ = 0;
    const bool full = ahead + 1 >= window; // written when the window was full: it was tried
    if (trying_ && full) {
        trying_ = false;
        hold_ns_ = kFirstHoldNs;
    }
    if (limit_ != kUnlimited && limit_ < cap && full && !trying_ && now_ns >= grow_at_ns_) {
        ++limit_;
        trying_ = true;
    }
}

} // namespace handd::pacing
