// A LATEST session's waiting frame: replacement, charge, taking, the paced gate.
#include "daemon/server/latest_frame.hpp"

namespace handd::server {

LatestFrame::LatestFrame(FrameAccount& account, double max_rate_hz, std::uint64_t session_id,
                         bool paced)
    : account_(account)
    , schedule_(max_rate_hz, session_id)
    , paced_(paced)
    , rate_hz_(max_rate_hz > 0 ? max_rate_hz : kUnlimitedRateHz) {}

void LatestFrame::setLinkDelay(std::int64_t round_trip_ns) {
    const double frames = static_cast<double>(round_trip_ns) * 1e-9 * rate_hz_;
    window_ = frames >= kMaxWindow - 1 ? kMaxWindow : 1 + static_cast<std::uint32_t>(frames);
}

bool LatestFrame::replace(std::shared_ptr<const v1::Frame> frame) {
    const bool conflated = holding() && due_;
    clear();
    seq_ = frame->seq();
    tick_ns_ = frame->tick_monotonic_ns();
    due_ = schedule_.due(tick_ns_);
    frame_ = std::move(frame);
    return conflated;
}

bool LatestFrame::attach(wire::SharedBytes bytes) {
    if (bytes_)
        account_.release(bytes_->size());
    bytes_.reset();
    if (!account_.charge(bytes->size())) {
        clear();
        return false;
    }
    bytes_ = std::move(bytes);
    return true;
}

wire::SharedBytes LatestFrame::take(bool grouped, std::int64_t now_ns) {
    schedule_.taken(tick_ns_, grouped);
    due_ = false;
    unread_since_ns_ = 0;
    cleared_ = false;
    // The gate let it go: fewer than window_ (<= kMaxWindow) were unread.
    if (paced_ && unread_count_ < kMaxWindow) {
        unread_[unread_count_] = Unread{seq_, now_ns, unread_count_, window()};
        ++unread_count_;
    }
    frame_.reset();
    return std::move(bytes_);
}

// Reading a frame reads every one written before it (a conflating client returns the newest
// of what it has read).
bool LatestFrame::frameRead(std::uint64_t seq, std::int64_t now_ns) {
    std::uint32_t read = 0;
    while (read < unread_count_ && unread_[read].seq <= seq)
        ++read;
    if (!paced_ || read == 0)
        return false;
    const bool was_held = awaitingRead();
    // The newest frame read says how long the link took (a conflating client reads the
    // others unparsed, at the same time).
    if (const Unread& newest = unread_[read - 1]; now_ns != kNoTime && newest.written_ns != kNoTime)
        watch_.read(newest.written_ns, newest.ahead, newest.window, window_, now_ns);
    for (std::uint32_t i = read; i < unread_count_; ++i)
        unread_[i - read] = unread_[i];
    unread_count_ -= read;
    return was_held && holding();
}

void LatestFrame::clear() {
    if (bytes_)
        account_.release(bytes_->size());
    bytes_.reset();
    frame_.reset();
    cleared_ = false;
}

} // namespace handd::server
