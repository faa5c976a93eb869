// The writes of one fan-out pass, issued together: one io_uring submission, else sendmsg each.
#include "daemon/server/send_batch.hpp"

#include <cerrno>
#include <cstring>

#include <sys/socket.h>
#if HANDD_HAVE_LIBURING
#include <liburing.h>
#endif

#include "daemon/log/log.hpp"

namespace handd::server {

// Without liburing at build time (HANDD_HAVE_LIBURING unset) the ring never exists and every
// write goes out with sendmsg; the fallback reason says why.
struct SendBatch::Ring {
#if HANDD_HAVE_LIBURING
    io_uring ring{};
#endif
    std::vector<msghdr> headers;
};

namespace {

long sendNow(int fd, std::span<const iovec> iov) {
    msghdr msg{};
    msg.msg_iov = const_cast<iovec*>(iov.data());
    msg.msg_iovlen = iov.size();
    for (;;) {
        const ssize_t n = ::sendmsg(fd, &msg, MSG_DONTWAIT | MSG_NOSIGNAL);
        if (n >= 0)
            return static_cast<long>(n);
        if (errno != EINTR)
            return -errno;
    }
}

} // namespace

const char* backendName(SendBatch::Backend backend) {
    return backend == SendBatch::Backend::IoUring ? "io_uring" : "sendmsg";
}

SendBatch::SendBatch(bool use_io_uring, unsigned entries)
    : entries_(entries == 0 ? 1 : entries) {
    writes_.reserve(entries_);
    running_.reserve(entries_);
    if (use_io_uring && setUpRing(entries_))
        backend_ = Backend::IoUring;
}

SendBatch::~SendBatch() {
#if HANDD_HAVE_LIBURING
    if (ring_)
        io_uring_queue_exit(&ring_->ring);
#endif
}

void SendBatch::add(int fd, std::span<const iovec> iov, std::shared_ptr<Sink> sink) {
    writes_.push_back(Write{fd, iov, std::move(sink)});
}

void SendBatch::flush() {
    // Sinks may queue again from their callback (a session with more to say): loop until
    // nothing new was added.
    while (!writes_.empty()) {
        running_.swap(writes_);
        for (std::size_t first = 0; first < running_.size(); first += entries_)
            issue(first, std::min<std::size_t>(entries_, running_.size() - first));
        for (auto& w : running_)
            w.sink->onBatchedWrite(w.result, *this);
        running_.clear();
    }
}

#if !HANDD_HAVE_LIBURING
bool SendBatch::setUpRing(unsigned) {
    fallback_reason_ = "built without liburing";
    return false;
}

void SendBatch::issue(std::size_t first, std::size_t count) {
    for (std::size_t i = first; i < first + count; ++i)
        running_[i].result = sendNow(running_[i].fd, running_[i].iov);
}

void SendBatch::abandonRing(const char*, int) {}
#else
bool SendBatch::setUpRing(unsigned entries) {
    auto ring = std::make_unique<Ring>();
    io_uring_params params{};
    // SUBMIT_ALL (5.18): a write that fails at submission does not hold back the rest.
    params.flags = IORING_SETUP_SUBMIT_ALL;
    int err = io_uring_queue_init_params(entries, &ring->ring, &params);
    if (err == -EINVAL) {
        params = io_uring_params{};
        err = io_uring_queue_init_params(entries, &ring->ring, &params);
    }
    if (err < 0) {
        fallback_reason_ = std::string("io_uring_setup: ") + std::strerror(-err);
        return false;
    }
    ring->headers.resize(entries);
    ring_ = std::move(ring);
    return true;
}

void SendBatch::issue(std::size_t first, std::size_t count) {
    if (backend_ == Backend::Sendmsg) {
        for (std::size_t i = first; i < first + count; ++i)
            running_[i].result = sendNow(running_[i].fd, running_[i].iov);
        return;
    }
    io_uring& ring = ring_->ring;
    for (std::size_t k = 0; k < count; ++k) {
        Write& w = running_[first + k];
        msghdr& msg = ring_->headers[k];
        msg = msghdr{};
        msg.msg_iov = const_cast<iovec*>(w.iov.data());
        msg.msg_iovlen = w.iov.size();
        io_uring_sqe* sqe = io_uring_get_sqe(&ring); // never null: count <= entries, SQ empty
        // MSG_DONTWAIT: a full socket completes with -EAGAIN at once instead of parking a
        // poll in the kernel, so every completion is ready when the submission returns.
        io_uring_prep_sendmsg(sqe, w.fd, &msg, MSG_DONTWAIT | MSG_NOSIGNAL);
        io_uring_sqe_set_data64(sqe, k);
        w.result = -ECANCELED;
    }
    std::size_t submitted = 0;
    while (submitted < count) {
        const int n = io_uring_submit(&ring);
        if (n == -EINTR)
            continue;
        if (n <= 0) {
            // Entries never submitted go with the ring, so nothing is sent twice.
            abandonRing("submit", n < 0 ? -n : EIO);
            for (std::size_t i = first + submitted; i < first + count; ++i)
                running_[i].result = sendNow(running_[i].fd, running_[i].iov);
            return;
        }
        submitted += static_cast<std::size_t>(n);
    }
    for (std::size_t reaped = 0; reaped < submitted;) {
        io_uring_cqe* cqe = nullptr;
        int err = io_uring_peek_cqe(&ring, &cqe);
        if (err == -EAGAIN)
            err = io_uring_wait_cqe(&ring, &cqe); // not expected: the writes do not block
        if (err == -EINTR)
            continue;
        if (err < 0) {
            // Writes not reaped keep -ECANCELED: their sessions close with a write error,
            // since how much of them went out is unknown.
            abandonRing("completion", -err);
            return;
        }
        const auto k = static_cast<std::size_t>(io_uring_cqe_get_data64(cqe));
        if (k < count)
            running_[first + k].result = cqe->res;
        io_uring_cqe_seen(&ring, cqe);
        ++reaped;
    }
}

// The ring is unusable (out of memory, a policy change): sendmsg from now on, for good.
void SendBatch::abandonRing(const char* what, int err) {
    log::server().error("io_uring {}: {}; frames go out with sendmsg from now on", what,
                        std::strerror(err));
    io_uring_queue_exit(&ring_->ring);
    ring_.reset();
    backend_ = Backend::Sendmsg;
    fallback_reason_ = std::string("io_uring ") + what + " failed: " + std::strerror(err);
}
#endif

} // namespace handd::server
