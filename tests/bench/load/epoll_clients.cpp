// N clients multiplexed in this process: non-blocking sockets, one epoll, our own reader.
#include <cerrno>
#include <cstring>
#include <memory>

#include <fcntl.h>
#include <sys/epoll.h>
#include <unistd.h>

#include "tests/bench/load/clients.hpp"

namespace handd::load {
namespace {

struct Conn {
    int fd = -1;
    Reader reader;
    ClientStats stats;
    Delivery delivery;
    Conn(std::size_t cap, Delivery d)
        : reader(cap)
        , delivery(d) {}
};

void fail(Conn& c, int epfd, const std::string& why) {
    c.stats.failed = true;
    if (c.stats.error.empty())
        c.stats.error = why;
    ::epoll_ctl(epfd, EPOLL_CTL_DEL, c.fd, nullptr);
    ::close(c.fd);
    c.fd = -1;
}

// Drains what the socket has, a bounded number of reads so one busy client cannot starve the
// others; all messages of one read share the receipt time taken right after it. A short read
// emptied the socket (epoll is level-triggered), so it ends the drain without the extra read
// that would only return EAGAIN: that read doubled this tool's syscalls.
void drain(Conn& c, int epfd, const Window& w) {
    constexpr std::size_t kChunk = 64 * 1024;
    for (int reads = 0; reads < 16 && c.fd >= 0; ++reads) {
        char* space = c.reader.space(kChunk);
        const ssize_t n = ::read(c.fd, space, kChunk);
        const std::int64_t now = monotonicNs();
        if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK))
            return;
        if (n < 0 && errno == EINTR)
            continue;
        if (n <= 0)
            return fail(c, epfd, n == 0 ? "EOF" : std::strerror(errno));
        c.reader.commit(static_cast<std::size_t>(n));
        if (now >= w.start_ns && now < w.end_ns)
            c.stats.bytes += static_cast<std::uint64_t>(n);
        std::string_view msg;
        const std::uint64_t seq_before = c.stats.last_seq;
        for (;;) {
            const auto st = c.reader.next(msg);
            if (st == Reader::Status::NeedMore)
                break;
            if (st != Reader::Status::Message)
                return fail(c, epfd, "message over the size cap or bad length");
            c.stats.record(scanServerMessage(msg), now, w);
            if (c.stats.failed)
                return fail(c, epfd, c.stats.error);
        }
        c.stats.endRead();
        if (!acknowledgeRead(c.fd, c.delivery, seq_before, c.stats.last_seq))
            return fail(c, epfd, std::string("FrameRead: ") + std::strerror(errno));
        if (static_cast<std::size_t>(n) < kChunk)
            return;
    }
}

} // namespace

std::vector<ClientStats> runEpoll(const ClientPlan& plan, const Window& window,
                                  void (*on_window_start)(void*), void* arg, double& load_cpu_s) {
    const int epfd = ::epoll_create1(EPOLL_CLOEXEC);
    std::vector<std::unique_ptr<Conn>> conns;
    for (int i = 0; i < plan.total(); ++i) {
        auto c = std::make_unique<Conn>(plan.max_message_bytes, plan.deliveryOf(i));
        c->fd = connectTo(plan.target, plan.rcvbufOf(i));
        const std::string hello = encodeHello("handd_load", plan.contents, plan.deliveryOf(i));
        if (c->fd < 0 || !writeAll(c->fd, hello)) {
            c->stats.failed = true;
            c->stats.error = std::string("connect/Hello: ") + std::strerror(errno);
            if (c->fd >= 0)
                ::close(c->fd);
            c->fd = -1;
        } else {
            ::fcntl(c->fd, F_SETFL, ::fcntl(c->fd, F_GETFL) | O_NONBLOCK);
            epoll_event ev{};
            ev.events = EPOLLIN;
            ev.data.ptr = c.get();
            ::epoll_ctl(epfd, EPOLL_CTL_ADD, c->fd, &ev);
        }
        conns.push_back(std::move(c));
    }
    bool started = false;
    double cpu_at_start = 0;
    std::vector<epoll_event> events(512);
    // Bounded by time: at 1 ms per wait at most, and end_ns is a few seconds away.
    for (std::int64_t now = monotonicNs(); now < window.end_ns; now = monotonicNs()) {
        if (!started && now >= window.start_ns) {
            started = true;
            cpu_at_start = processCpuSeconds();
            on_window_start(arg);
        }
        const int n = ::epoll_wait(epfd, events.data(), static_cast<int>(events.size()), 1);
        for (int i = 0; i < n; ++i)
            drain(*static_cast<Conn*>(events[static_cast<std::size_t>(i)].data.ptr), epfd, window);
    }
    load_cpu_s = started ? processCpuSeconds() - cpu_at_start : 0.0;
    std::vector<ClientStats> out;
    for (auto& c : conns) {
        if (c->fd >= 0)
            ::close(c->fd);
        out.push_back(std::move(c->stats));
    }
    ::close(epfd);
    return out;
}

} // namespace handd::load
