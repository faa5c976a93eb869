// One client connection, its output side: frames offered and delivered to its policy, the
// reply lane, the writes (batched or through Asio) and the graceful close.
#include <algorithm>
#include <cerrno>
#include <system_error>

#include <linux/sockios.h>
#include <sys/ioctl.h>

#include "daemon/log/log.hpp"
#include "daemon/server/session.hpp"
#include "os/clock.hpp"

namespace handd::server {

namespace {

constexpr std::size_t kMaxControlLane = 1024; // replies/events waiting: more is a dead reader
constexpr std::size_t kMaxBatch = 64;         // messages gathered into one write
constexpr auto kLinger = std::chrono::milliseconds(500); // after Goodbye, wait for the FIN

// Bytes the kernel holds for the peer (TCP: not yet acknowledged; Unix: not yet read), -1
// when it cannot say.
int unreadBytes(int fd) {
    int n = 0;
    return ::ioctl(fd, SIOCOUTQ, &n) == 0 ? n : -1;
}

wire::SharedBytes goodbyeBytes(v1::GoodbyeReason reason, const std::string& text) {
    v1::ServerMessage m;
    m.mutable_goodbye()->set_reason(reason);
    m.mutable_goodbye()->set_message(text);
    return encodeServerMessage(m);
}

wire::SharedBytes framesDroppedBytes(const EveryFrameQueue::Loss& loss) {
    v1::ServerMessage m;
    auto& e = *m.mutable_event();
    e.set_monotonic_ns(os::monotonicNs());
    e.mutable_frames_dropped()->set_count(loss.count);
    e.mutable_frames_dropped()->set_first_seq(loss.first_seq);
    e.mutable_frames_dropped()->set_last_seq(loss.last_seq);
    return encodeServerMessage(m);
}

} // namespace

// Everything queued (not in flight) goes, its charge with it.
void Session::releaseQueued() {
    if (every_)
        every_->clear();
    if (latest_)
        latest_->clear();
}

// ---------------------------------------------------------------- frames

// Every frame published from now on is owed to this session: the mark is the newest one
// published so far, rounded down to the session's decimation grid.
void Session::startStreaming() {
    streaming_ = true;
    const std::uint64_t mark = shard_.streamFrom();
    if (every_)
        every_->startAt(mark);
}

std::int64_t Session::wantsFrameAt() const {
    if (!wantsFrames())
        return kNoFrameWanted;
    // Off-grid frames are not offered at all; by time the grid cannot be told, so every one.
    if (every_ || sub_.decimation > 1 || writing_)
        return 0;
    return latest_->wantsFrameAt();
}

bool Session::wantsEveryFrame() const {
    return wantsFrames() && (every_ || sub_.decimation > 1 || !latest_->rateLimited());
}

// Asked for every session before the frame is encoded for any: only a session that will
// write it now (or queue it, EVERY_FRAME) costs an encoding. A LATEST frame that a gate holds
// waits as the frame itself.
Session::Offer Session::offerFrame(const std::shared_ptr<const v1::Frame>& frame) {
    if (!wantsFrames() || frame->seq() % sub_.decimation != 0)
        return Offer::Skip;
    if (every_)
        return Offer::Write;
    if (latest_->replace(frame)) {
        ++conflated_;
        server_.counters.frames_conflated.fetch_add(1, std::memory_order_relaxed);
    }
    // Writing (Asio finishing a partial write): its completion looks at the frame again.
    if (!writing_ && !closed_ && latestGate() == LatestFrame::Verdict::Write)
        return Offer::Write;
    if (sub_.decimation > 1)
        encodeHeldNow(*frame);
    return Offer::Held;
}

void Session::deliverFrame(std::uint64_t seq, const wire::SharedBytes& bytes, SendBatch* batch) {
    if (!wantsFrames())
        return;
    if (latest_) {
        if (!latest_->attach(bytes)) // the budget is spent: a renderer skips this frame
            server_.counters.frames_dropped.fetch_add(1, std::memory_order_relaxed);
        return maybeWrite(batch);
    }
    const Clock::time_point now = Clock::now();
    if (const std::uint64_t lost = every_->offer(seq, bytes, now); lost > 0)
        server_.counters.frames_dropped.fetch_add(lost, std::memory_order_relaxed);
    if (every_->lastQueuedSeq() == seq)
        frameGiven(seq);
    if (every_->losingLongerThan(config_.slow_consumer_timeout, now))
        return goodbye(v1::GOODBYE_REASON_SLOW_CONSUMER,
                       "lost frames for " + std::to_string(config_.slow_consumer_timeout.count()) +
                           " ms without catching up",
                       DisconnectReason::SlowConsumer);
    maybeWrite(batch);
}

void Session::deliver(wire::SharedBytes message) {
    if (closing_ || closed_)
        return;
    if (control_.size() >= kMaxControlLane) {
        log::server().warn("client {} ({}): not reading its replies; dropped", id_, peer_);
        return close(DisconnectReason::WriteTimeout);
    }
    control_.push_back(std::move(message));
    maybeWrite();
}

// Events wait in the reply lane like replies: until the Welcome is written, nothing is.
void Session::deliverEvent(const wire::SharedBytes& message) {
    deliver(message);
}

// The frames due: the waiting LATEST one, the loss report, the EVERY_FRAME queue's head.
void Session::gatherFrames() {
    if (latest_)
        return gatherLatest();
    if (!every_)
        return;
    // Tell the logger what it lost before the frames that follow the gap (chained, the gap
    // may follow frames still queued: takeLoss says when).
    while (inflight_.size() < kMaxBatch) {
        if (const auto loss = every_->takeLoss())
            inflight_.push_back(framesDroppedBytes(*loss));
        if (every_->empty() || inflight_.size() >= kMaxBatch)
            break;
        inflight_.push_back(every_->pop());
        inflight_charged_ += inflight_.back()->size();
        ++inflight_frames_;
    }
}

void Session::maybeWrite(SendBatch* batch) {
    if (writing_ || closed_ || (welcome_pending_ && !closing_))
        return;
    if (ending() && !closing_ && every_->empty() && !every_->lossPending())
        queueGoodbye(std::move(ending_goodbye_), ending_why_); // the queued frames are written
    inflight_.clear();
    inflight_frames_ = 0;
    inflight_charged_ = 0;
    while (!control_.empty() && inflight_.size() < kMaxBatch) {
        inflight_.push_back(std::move(control_.front()));
        control_.pop_front();
    }
    // Not before the Welcome is queued: a Ping sent before the Hello waits for it.
    while (streaming_ && !pongs_.empty() && inflight_.size() < kMaxBatch) {
        inflight_.push_back(std::move(pongs_.front()));
        pongs_.pop_front();
    }
    if (!closing_ && !peer_shut_)
        gatherFrames();
    if (inflight_.empty()) {
        if (closing_)
            finishGracefully();
        else if (peer_shut_ && owesNothing())
            close(DisconnectReason::PeerClosed);
        return;
    }
    inflight_bytes_ = 0;
    for (const auto& b : inflight_)
        inflight_bytes_ += b->size();
    writing_ = true;
    if (!batch || tls_)
        return writeAsync(0);
    iov_.clear();
    for (const auto& b : inflight_)
        iov_.push_back(iovec{const_cast<char*>(b->data()), b->size()}); // sendmsg only reads
    batch->add(socket_.native_handle(), iov_, shared_from_this());
}

// ---------------------------------------------------------------- writing

void Session::onBatchedWrite(long result, SendBatch& batch) {
    if (closed_) {
        writing_ = false;
        return;
    }
    if (result >= 0 && static_cast<std::size_t>(result) == inflight_bytes_) {
        wrote();
        return maybeWrite(&batch);
    }
    if (result >= 0 || result == -EAGAIN || result == -EWOULDBLOCK) {
        server_.counters.writes_deferred.fetch_add(1, std::memory_order_relaxed);
        return writeAsync(result > 0 ? static_cast<std::size_t>(result) : 0);
    }
    writing_ = false;
    log::server().info(
        "client {} ({}): write error: {}", id_, peer_,
        std::error_code(static_cast<int>(-result), std::system_category()).message());
    close(closing_ ? close_reason_ : DisconnectReason::WriteError);
}

void Session::wrote() {
    writing_ = false;
    server_.counters.frames_sent.fetch_add(inflight_frames_, std::memory_order_relaxed);
    server_.counters.bytes_sent.fetch_add(inflight_bytes_, std::memory_order_relaxed);
    account_.release(inflight_charged_);
    inflight_charged_ = 0;
    inflight_.clear();
}

void Session::writeAsync(std::size_t written) {
    if (latest_)
        shard_.wakeForFrames(); // once written, the newest frame is looked at
    buffers_.clear();
    for (const auto& b : inflight_) {
        if (written >= b->size()) {
            written -= b->size();
            continue;
        }
        buffers_.emplace_back(asio::buffer(*b) + written);
        written = 0;
    }
    if (tls_) {
        // One piece: OpenSSL makes a record of each buffer it is given, so a batch of small
        // messages would cost a record (and a send) each.
        tls_out_.clear();
        for (const auto& b : buffers_)
            tls_out_.append(static_cast<const char*>(b.data()), b.size());
        buffers_.assign(1, asio::buffer(tls_out_));
    }
    armWriteDeadline();
    writeSome();
}

// The write timeout is for a client that takes nothing: each piece the socket takes gives the
// write a new deadline, and so does a peer that read from the kernel's queue meanwhile (the
// socket is writable again only once a good part of its buffer is free, which a slow reader
// may take longer than the timeout to free). A reader that keeps reading, however slowly, is
// the slow-consumer policy's (its queue's bound and slow_consumer_timeout), not dropped
// mid-batch. A LATEST session (a renderer) has latest_unread_timeout instead: paused (a
// debugger, a laptop lid) it takes nothing, and a write larger than the socket's buffers (a
// large scene's scene_changed, over a Unix socket's small one) would otherwise drop it after
// write_timeout, where protocol.md gives a paused renderer that long.
void Session::armWriteDeadline() {
    const auto generation = ++write_generation_;
    write_unread_ = unreadBytes(socket_.native_handle());
    write_timer_.expires_after(latest_ ? config_.latest_unread_timeout : config_.write_timeout);
    write_timer_.async_wait([self = shared_from_this(), generation](std::error_code ec) {
        if (ec || self->closed_ || !self->writing_ || self->write_generation_ != generation)
            return;
        const int unread = unreadBytes(self->socket_.native_handle());
        if (unread >= 0 && unread < self->write_unread_)
            return self->armWriteDeadline();
        const bool renderer = self->latest_.has_value();
        const auto waited =
            renderer ? self->config_.latest_unread_timeout : self->config_.write_timeout;
        log::server().warn("client {} ({}) '{}': took no byte for {} ms; dropped", self->id_,
                           self->peer_, self->name_, waited.count());
        self->close(renderer ? DisconnectReason::Unread : DisconnectReason::WriteTimeout);
    });
}

void Session::writeSome() {
    auto done = [self = shared_from_this()](std::error_code ec, std::size_t n) {
        self->onWroteSome(ec, n);
    };
    if (tls_)
        return tls_->writeSome(buffers_.front(), std::move(done));
    socket_.async_write_some(buffers_, std::move(done));
}

void Session::onWroteSome(std::error_code ec, std::size_t n) {
    if (ec || closed_)
        return onAsyncWritten(ec);
    std::size_t done = 0;
    while (done < buffers_.size() && n >= buffers_[done].size())
        n -= buffers_[done++].size();
    buffers_.erase(buffers_.begin(), buffers_.begin() + static_cast<std::ptrdiff_t>(done));
    if (buffers_.empty())
        return onAsyncWritten({});
    buffers_.front() += n;
    armWriteDeadline();
    writeSome();
}

void Session::onAsyncWritten(std::error_code ec) {
    write_timer_.cancel();
    if (closed_) {
        writing_ = false;
        return;
    }
    if (ec) {
        writing_ = false;
        log::server().info("client {} ({}): write error: {}", id_, peer_,
                           tls_ ? TlsStream::describe(ec) : ec.message());
        // A peer that closed its end while a write was on its way (EPIPE, ECONNRESET: a
        // handlog --count done, a client's close()) left, as its end-of-file says on a read;
        // only the other errors are the link's.
        const bool left = ec == asio::error::broken_pipe || ec == asio::error::connection_reset;
        return close(closing_ ? close_reason_
                     : left   ? DisconnectReason::PeerClosed
                              : DisconnectReason::WriteError);
    }
    wrote();
    maybeWrite();
}

void Session::goodbye(v1::GoodbyeReason reason, const std::string& text, DisconnectReason why) {
    if (closing_ || closed_)
        return;
    log::server().info("client {} ({}) '{}': goodbye: {}", id_, peer_, name_, text);
    if (tls_ &&
        !tls_ready_) // no TLS to say it through yet: the handshake's deadline, a full server
        return close(why);
    queueGoodbye(goodbyeBytes(reason, text), why);
    maybeWrite();
}

// Nothing is sent after the Goodbye but what is already on its way; the session closes once
// it is written.
void Session::queueGoodbye(wire::SharedBytes bytes, DisconnectReason why) {
    closing_ = true;
    close_reason_ = why;
    ++deadline_generation_;
    deadline_timer_.cancel();
    releaseQueued();
    pongs_.clear();
    control_.push_back(std::move(bytes));
}

void Session::goodbyeAfterQueued(v1::GoodbyeReason reason, const std::string& text,
                                 DisconnectReason why) {
    if (closing_ || closed_ || ending())
        return;
    if (!every_ || (every_->empty() && !every_->lossPending()))
        return goodbye(reason, text, why);
    log::server().info("client {} ({}) '{}': goodbye after its {} queued frames: {}", id_, peer_,
                       name_, every_->size(), text);
    ending_goodbye_ = goodbyeBytes(reason, text);
    ending_why_ = why;
    maybeWrite();
}

std::size_t Session::framesQueued() const {
    return every_ && !closed_ ? every_->size() : 0;
}

void Session::finishGracefully() {
    said_goodbye_ = true;
    // Half-close so the peer reads the Goodbye before the FIN, and keep reading: closing
    // with unread input would send a reset that can destroy the Goodbye in flight.
    std::error_code ignored;
    socket_.shutdown(asio::socket_base::shutdown_send, ignored);
    linger_timer_.expires_after(kLinger);
    linger_timer_.async_wait([self = shared_from_this()](std::error_code ec) {
        if (!ec)
            self->close(self->close_reason_);
    });
}

void Session::close(DisconnectReason why) {
    if (closed_)
        return;
    closed_ = true;
    gone_.store(true, std::memory_order_relaxed);
    std::error_code ignored;
    write_timer_.cancel();
    linger_timer_.cancel();
    deadline_timer_.cancel();
    socket_.shutdown(asio::socket_base::shutdown_both, ignored);
    socket_.close(ignored);
    control_.clear();
    pongs_.clear();
    releaseQueued();
    // In-flight bytes stay referenced until their write completes, but the session is gone
    // from the budget's point of view now.
    account_.releaseAll();
    inflight_charged_ = 0;
    shard_.sessionEnded(*this, why);
}

} // namespace handd::server
