// The EVERY_FRAME queue: bounds, overflow, the loss record, the losing spell.
#include "daemon/server/every_frame_queue.hpp"

#include <algorithm>

namespace handd::server {

EveryFrameQueue::EveryFrameQueue(FrameAccount& account, std::size_t max_frames,
                                 std::size_t max_bytes, std::uint32_t decimation, bool chained)
    : account_(account)
    , max_frames_(max_frames)
    , max_bytes_(max_bytes)
    , decimation_(std::max<std::uint32_t>(1, decimation))
    , chained_(chained) {}

void EveryFrameQueue::startAt(std::uint64_t published_seq) {
    last_offered_seq_ = published_seq - published_seq % decimation_;
}

std::uint64_t EveryFrameQueue::offer(std::uint64_t seq, wire::SharedBytes bytes,
                                     Clock::time_point now) {
    lost_in_offer_ = 0;
    const std::uint64_t d = decimation_;
    // Frames the server lost before the fan-out (its hand-off overflowed): a gap in what this
    // session is offered. Not the client's fault, so no losing spell. Frames published before
    // the session streamed, still in the hand-off, come too (older than the mark: no gap, and
    // the mark stays).
    if (seq > last_offered_seq_ + d)
        noteLost(last_offered_seq_ + d, seq - d, (seq - last_offered_seq_) / d - 1);
    last_offered_seq_ = std::max(last_offered_seq_, seq);
    const std::size_t size = bytes->size();
    if (chained_) {
        const bool room = frames_.empty() ||
                          (frames_.size() < max_frames_ && account_.held() + size <= max_bytes_);
        if (room && account_.charge(size)) {
            frames_.emplace_back(seq, std::move(bytes));
            last_queued_seq_ = seq;
        } else {
            lose(seq, now);
        }
        return lost_in_offer_;
    }
    // Room by the session's own bounds first, then by the shared budget: the oldest go.
    while (!frames_.empty() &&
           (frames_.size() >= max_frames_ || account_.held() + size > max_bytes_))
        dropOldest(now);
    bool charged = account_.charge(size);
    while (!charged && !frames_.empty()) {
        dropOldest(now);
        charged = account_.charge(size);
    }
    if (charged) {
        frames_.emplace_back(seq, std::move(bytes));
        last_queued_seq_ = seq;
    } else
        lose(seq, now);
    return lost_in_offer_;
}

wire::SharedBytes EveryFrameQueue::pop() {
    wire::SharedBytes bytes = std::move(frames_.front().second);
    frames_.pop_front();
    return bytes;
}

std::optional<EveryFrameQueue::Loss> EveryFrameQueue::takeLoss() {
    if (lost_.count == 0)
        return std::nullopt;
    // Chained, the frames lost came after those still queued: the report follows them.
    if (chained_ && !frames_.empty() && frames_.front().first < lost_.first_seq)
        return std::nullopt;
    return std::exchange(lost_, Loss{});
}

void EveryFrameQueue::clear() {
    for (const auto& f : frames_)
        account_.release(f.second->size());
    frames_.clear();
}

void EveryFrameQueue::dropOldest(Clock::time_point now) {
    const auto& [seq, bytes] = frames_.front();
    account_.release(bytes->size());
    lose(seq, now);
    frames_.pop_front();
}

void EveryFrameQueue::lose(std::uint64_t seq, Clock::time_point now) {
    noteLost(seq, seq, 1);
    // A reader that loses nothing for kCaughtUpAfter has caught up: the next loss starts a
    // new spell. Judged by time, not by a write that went out whole, since a loop stalled on
    // a busy machine makes no frames for a while and lets a reader that lags for good look
    // caught up between two of them.
    if (!losing_since_ || now - last_loss_ > kCaughtUpAfter)
        losing_since_ = now;
    last_loss_ = now;
}

void EveryFrameQueue::noteLost(std::uint64_t first, std::uint64_t last, std::uint64_t count) {
    lost_.first_seq = lost_.count == 0 ? first : std::min(lost_.first_seq, first);
    lost_.last_seq = lost_.count == 0 ? last : std::max(lost_.last_seq, last);
    lost_.count += count;
    lost_in_offer_ += count;
}

} // namespace handd::server
