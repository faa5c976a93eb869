// What bounds a LATEST session's frame age, as the socket sees it: the kernel's queue, the
// shard's sweep, the client's FrameRead; LatestFrame decides, this file asks and acts.
#include <linux/sockios.h>
#include <sys/ioctl.h>
#include <sys/socket.h>

#include "daemon/server/frame_encoding.hpp"
#include "daemon/server/link_delay.hpp"
#include "daemon/server/session.hpp"
#include "os/clock.hpp"

namespace handd::server {

namespace {

// SO_SNDBUF of a LATEST session (the kernel doubles it for its bookkeeping): room for one
// whole frame of every content (about 6 kB, 32 kB in the tests) and the replies, so the
// kernel never holds a backlog of frames for a renderer. A larger frame goes out in parts.
constexpr int kLatestSendBuffer = 64 * 1024;

} // namespace

// No TCP_NOTSENT_LOWAT: sendmsg stops at that mark, so a frame larger than it, written
// while the client's window is shut, would stay in part in user space under the write timeout
// and a renderer that pauses for longer would be dropped. The SIOCOUTQNSD check below keeps
// the unsent queue to one frame already; the whole frame fits the send buffer.
void Session::limitKernelQueue() {
    const int fd = socket_.native_handle();
    const std::size_t configured = config_.send_buffer_bytes;
    if (configured == 0 || configured > static_cast<std::size_t>(kLatestSendBuffer))
        ::setsockopt(fd, SOL_SOCKET, SO_SNDBUF, &kLatestSendBuffer, sizeof(kLatestSendBuffer));
}

// Whether bytes this session was sent still wait in the kernel: for TCP those not yet sent
// (SIOCOUTQNSD: sent ones sit in the peer's receive buffer, out of the server's sight;
// clients/lib reads all of it and keeps the newest), for a Unix socket those the peer has not
// yet read (SIOCOUTQ: its skbs are charged to the sender until read). An ioctl that fails
// says nothing waits.
bool Session::kernelBusy() const {
    int bytes = 0;
    const unsigned long request = peer_key_.unix_peer ? SIOCOUTQ : SIOCOUTQNSD;
    if (::ioctl(const_cast<Socket&>(socket_).native_handle(), request, &bytes) != 0)
        return false;
    return bytes > 0;
}

// The gates of the waiting frame; not yet due, or the last one still in the kernel, it stays
// (a newer frame replaces it) and the shard's sweep makes sure the newest goes out even if no
// tick follows (then due by the clock: the daemon may be paused).
LatestFrame::Verdict Session::latestGate() {
    std::optional<std::int64_t> retry_now;
    if (looking_again_)
        retry_now = os::monotonicNs();
    return latest_->gate(retry_now, [this] { return kernelBusy(); });
}

// The waiting frame, when its gates let it go; encoded here when it waited as the frame
// (a write's completion, a reply or the sweep let it go, not a tick).
void Session::gatherLatest() {
    if (!latest_->holding() || latestGate() != LatestFrame::Verdict::Write)
        return;
    if (!latest_->encoded()) {
        const v1::Frame& frame = latest_->frame();
        const FrameNeed need = frameNeed(frame);
        wire::SharedBytes bytes;
        if (!need.objects)
            bytes = frameSubsetMessage(encodeFrameMessage(frame), sub_.contents);
        else if (shard_.objects().seq() == frame.seq())
            bytes = shard_.objectsFrame(frame, sub_.contents, need.base);
        // else the mirror went past the frame (never, encodeHeldNow): it is skipped, a newer
        // one follows
        if (!bytes || !latest_->attach(std::move(bytes))) {
            latest_->clear();
            server_.counters.frames_dropped.fetch_add(1, std::memory_order_relaxed);
            return;
        }
    }
    frameGiven(latest_->seq());
    std::int64_t now = LatestFrame::kNoTime;
    if (sub_.paced && !peer_key_.unix_peer)
        now = measureLink();
    inflight_.push_back(
        latest_->take(shard_.groupsRates(), latest_->timesReads() ? now : LatestFrame::kNoTime));
    inflight_charged_ += inflight_.back()->size();
    ++inflight_frames_;
}

// A paced TCP session's window cap follows the link's round trip, looked at once a second
// (the kernel's minimum moves only when the path changes); CLOCK_MONOTONIC now, which times
// the write.
std::int64_t Session::measureLink() {
    const std::int64_t now = os::monotonicNs();
    if (now >= link_measured_until_ns_) {
        link_measured_until_ns_ = now + 1'000'000'000;
        latest_->setLinkDelay(tcpMinRttNs(socket_.native_handle()));
    }
    return now;
}

// The client has read up to `seq`. Reading the last frame written (or claiming a later one)
// frees the session for the next, which goes with the next tick's batch: a frame newer than
// the one held, and one write among the tick's instead of one of its own (writing the held
// frame at once cost more CPU and gave older frames at 64 clients a tick). The shard's sweep
// sends the held one should no tick come. An older seq, or an unpaced session, changes nothing.
void Session::onFrameRead(std::uint64_t seq) {
    if (latest_)
        latest_->frameRead(seq, latest_->timesReads() ? os::monotonicNs() : LatestFrame::kNoTime);
}

// One timer per shard instead of one per session: a renderer's own retry timer was re-armed
// ten times a second while its frames waited for their rate, nearly always at 60 Hz on a
// 1 kHz daemon; the shard's sweep looks at all of them with one.
void Session::lookAgain() {
    if (closed_ || closing_ || !latest_ || !latest_->holding())
        return;
    looking_again_ = true;
    maybeWrite();
    looking_again_ = false;
    const auto grace = config_.latest_unread_timeout;
    if (latest_->unreadFor(os::monotonicNs(), std::chrono::nanoseconds(grace).count()))
        goodbye(v1::GOODBYE_REASON_SLOW_CONSUMER,
                "read nothing for " + std::to_string(grace.count()) + " ms while frames were due",
                DisconnectReason::Unread);
}

} // namespace handd::server
