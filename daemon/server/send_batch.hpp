// The writes of one fan-out pass, issued together: one io_uring submission, else sendmsg each.
#pragma once

#include <cstddef>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <sys/uio.h>

namespace handd::server {

// Every write is non-blocking: it completes at once, in full or in part, or fails with
// -EAGAIN, so a pass never waits on a client. What is left over is the writer's to finish
// (the session hands it to Asio, which waits for the socket to drain).
//
// Why: on loopback TCP each send is a syscall whose cost is mostly fixed; at 64 clients and
// 1 kHz the syscalls alone were half a core. io_uring takes the whole pass in one
// io_uring_enter. Kernels or seccomp policies that refuse io_uring get plain sendmsg.
class SendBatch {
public:
    class Sink {
    public:
        virtual ~Sink() = default;
        // `result`: bytes written (possibly fewer than asked), or -errno. `batch` is the one
        // being flushed: what the sink adds to it goes out in the same flush.
        virtual void onBatchedWrite(long result, SendBatch& batch) = 0;
    };

    enum class Backend { IoUring, Sendmsg };

    // `use_io_uring` false, or io_uring refused by the kernel: sendmsg. `entries` bounds
    // the writes per submission; a longer pass is submitted in several.
    explicit SendBatch(bool use_io_uring, unsigned entries = 256);
    ~SendBatch();
    SendBatch(const SendBatch&) = delete;
    SendBatch& operator=(const SendBatch&) = delete;

    Backend backend() const { return backend_; }
    // Why io_uring is not in use (empty when it is, or when it was not asked for).
    const std::string& fallbackReason() const { return fallback_reason_; }

    // Queues one write of `iov` on `fd`. `iov` and what it points to must stay valid until
    // the sink's onBatchedWrite has run.
    void add(int fd, std::span<const iovec> iov, std::shared_ptr<Sink> sink);
    // Issues what is queued and runs every queued sink's onBatchedWrite, in queue order.
    // A sink may add again from there: that write goes out in this same flush.
    void flush();
    std::size_t queued() const { return writes_.size(); }

private:
    struct Write {
        int fd;
        std::span<const iovec> iov;
        std::shared_ptr<Sink> sink;
        long result = 0;
    };
    void issue(std::size_t first, std::size_t count); // results for running_[first, first+count)
    bool setUpRing(unsigned entries);
    void abandonRing(const char* what, int err);

    Backend backend_ = Backend::Sendmsg;
    std::string fallback_reason_;
    struct Ring;
    std::unique_ptr<Ring> ring_;
    unsigned entries_ = 0;
    std::vector<Write> writes_;
    std::vector<Write> running_;
};

const char* backendName(SendBatch::Backend backend);

} // namespace handd::server
