// N clients multiplexed in this process: non-blocking sockets, one epoll, our own reader.
#include <cerrno>
#include <cstring>
#include <memory>

#include <fcntl.h>
#include <openssl/ssl.h>
#include <sys/epoll.h>
#include <unistd.h>

#include "tests/bench/load/clients.hpp"

namespace handd::load {
namespace {

struct Conn {
    int fd = -1;
    SSL* ssl = nullptr; // tls: the session, handshaken before the fd became non-blocking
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

// One read of what the connection has: bytes, 0 for none now (EAGAIN), -1 and `why` when it
// ended. Through TLS, what OpenSSL holds decrypted counts as there.
ssize_t readSome(Conn& c, char* into, std::size_t n, std::string& why) {
    if (!c.ssl) {
        const ssize_t r = ::read(c.fd, into, n);
        if (r > 0)
            return r;
        if (r < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR))
            return 0;
        why = r == 0 ? "EOF" : std::strerror(errno);
        return -1;
    }
    const int r = SSL_read(c.ssl, into, static_cast<int>(n));
    if (r > 0)
        return r;
    if (SSL_get_error(c.ssl, r) == SSL_ERROR_WANT_READ)
        return 0;
    why = "TLS read failed or EOF";
    return -1;
}

// A blocking TLS handshake and the Hello through it; nullptr on failure.
SSL* startTls(int fd, const std::string& hello) {
    static SSL_CTX* ctx = [] {
        SSL_CTX* x = SSL_CTX_new(TLS_client_method());
        SSL_CTX_set_min_proto_version(x, TLS1_2_VERSION);
        SSL_CTX_set_verify(x, SSL_VERIFY_NONE, nullptr); // the tool's own self-signed daemon
        return x;
    }();
    SSL* ssl = SSL_new(ctx);
    SSL_set_fd(ssl, fd);
    if (SSL_connect(ssl) != 1 || SSL_write(ssl, hello.data(), static_cast<int>(hello.size())) !=
                                     static_cast<int>(hello.size())) {
        SSL_free(ssl);
        return nullptr;
    }
    return ssl;
}

// Drains what the socket has, a bounded number of reads so one busy client cannot starve the
// others; all messages of one read share the receipt time taken right after it. A short read
// emptied the socket (epoll is level-triggered), so it ends the drain without the extra read
// that would only return EAGAIN: that read doubled this tool's syscalls.
void drain(Conn& c, int epfd, const Window& w) {
    constexpr std::size_t kChunk = 64 * 1024;
    for (int reads = 0; reads < 16 && c.fd >= 0; ++reads) {
        char* space = c.reader.space(kChunk);
        std::string why;
        const ssize_t n = readSome(c, space, kChunk, why);
        const std::int64_t now = monotonicNs();
        if (n == 0)
            return;
        if (n < 0)
            return fail(c, epfd, why);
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
        // Through TLS a read returns one record: go on until OpenSSL has nothing.
        if (static_cast<std::size_t>(n) < kChunk && !c.ssl)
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
        bool sent = false;
        if (c->fd >= 0 && plan.target.tls)
            sent = (c->ssl = startTls(c->fd, hello)) != nullptr;
        else if (c->fd >= 0)
            sent = writeAll(c->fd, hello);
        if (!sent) {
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
        if (c->ssl)
            SSL_free(c->ssl);
        if (c->fd >= 0)
            ::close(c->fd);
        out.push_back(std::move(c->stats));
    }
    ::close(epfd);
    return out;
}

} // namespace handd::load
