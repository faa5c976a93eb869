// handd_floor's clients: the least work a server does to stream frames over TCP.
#include "tests/bench/floor/fanout.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/epoll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include "handd/v1/handd.pb.h"

namespace handd::floor {
namespace {

int listenOn(const sockaddr* sa, socklen_t len, const std::string& name) {
    const int fd = ::socket(sa->sa_family, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
    const int one = 1;
    if (sa->sa_family == AF_INET)
        ::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof(one));
    if (fd < 0 || ::bind(fd, sa, len) != 0 || ::listen(fd, 1024) != 0)
        throw std::runtime_error("listen " + name + ": " + std::strerror(errno));
    return fd;
}

} // namespace

Fanout::Fanout(const Args& args)
    : args_(args) {
    sockaddr_in in{};
    in.sin_family = AF_INET;
    in.sin_port = htons(args.tcp_port);
    in.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    listeners_.push_back(listenOn(reinterpret_cast<sockaddr*>(&in), sizeof(in),
                                  "tcp://127.0.0.1:" + std::to_string(args.tcp_port)));
    if (!args.unix_path.empty()) {
        sockaddr_un un{};
        un.sun_family = AF_UNIX;
        if (args.unix_path.size() >= sizeof(un.sun_path))
            throw std::runtime_error("listen unix:" + args.unix_path + ": path too long");
        std::memcpy(un.sun_path, args.unix_path.c_str(), args.unix_path.size());
        ::unlink(args.unix_path.c_str());
        listeners_.push_back(
            listenOn(reinterpret_cast<sockaddr*>(&un), sizeof(un), "unix:" + args.unix_path));
    }
}

Fanout::~Fanout() {
    for (const auto& c : clients_)
        ::close(c->fd);
    for (int fd : listeners_)
        ::close(fd);
    if (!args_.unix_path.empty())
        ::unlink(args_.unix_path.c_str());
}

void Fanout::watch(int epoll_fd) {
    for (int fd : listeners_) {
        epoll_event ev{};
        ev.events = EPOLLIN;
        ev.data.fd = fd;
        ::epoll_ctl(epoll_fd, EPOLL_CTL_ADD, fd, &ev);
    }
}

void Fanout::onReadable(int epoll_fd, int fd) {
    if (std::find(listeners_.begin(), listeners_.end(), fd) != listeners_.end()) {
        accept(epoll_fd, fd);
        return;
    }
    for (std::size_t i = 0; i < clients_.size(); ++i)
        if (clients_[i]->fd == fd) {
            read(*clients_[i]);
            if (clients_[i]->fd < 0)
                close(i);
            return;
        }
}

void Fanout::accept(int epoll_fd, int listener) {
    for (;;) {
        const int fd = ::accept4(listener, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
        if (fd < 0)
            return; // EAGAIN, or a peer gone before it was taken
        const int one = 1;
        ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof(one)); // fails on Unix: fine
        auto c = std::make_unique<Client>();
        c->fd = fd;
        epoll_event ev{};
        ev.events = EPOLLIN;
        ev.data.fd = fd;
        ::epoll_ctl(epoll_fd, EPOLL_CTL_ADD, fd, &ev);
        clients_.push_back(std::move(c));
    }
}

// Only the Hello matters (delivery and rate); whatever else a client says is read and dropped.
void Fanout::read(Client& c) {
    for (;;) {
        char* space = c.reader.space(16 * 1024);
        const ssize_t n = ::recv(c.fd, space, 16 * 1024, MSG_DONTWAIT);
        if (n < 0 && errno == EINTR)
            continue;
        if (n < 0 && errno == EAGAIN)
            return;
        if (n <= 0) {
            ::close(c.fd);
            c.fd = -1;
            return;
        }
        c.reader.commit(static_cast<std::size_t>(n));
        std::string_view msg;
        wire::ReadStatus st;
        while ((st = c.reader.next(msg)) == wire::ReadStatus::Message) {
            v1::ClientMessage m;
            if (c.subscribed || !m.ParseFromArray(msg.data(), static_cast<int>(msg.size())) ||
                !m.has_hello())
                continue;
            const auto& sub = m.hello().subscription();
            const double rate = sub.delivery() == v1::DELIVERY_LATEST ? sub.max_rate_hz() : 0;
            if (rate > 0 && std::isfinite(rate))
                c.interval_ns = static_cast<std::int64_t>(std::llround(1e9 / rate));
            // Phases spread as handd spreads them, so 64 clients at 90 Hz do not share ticks.
            c.phase_ns =
                static_cast<std::int64_t>(static_cast<double>((++ids_ * 2654435761u) % 1024) /
                                          1024.0 * static_cast<double>(c.interval_ns));
            c.subscribed = true;
        }
        if (st != wire::ReadStatus::NeedMore) {
            ::close(c.fd);
            c.fd = -1;
            return;
        }
    }
}

void Fanout::close(std::size_t index) {
    clients_.erase(clients_.begin() + static_cast<std::ptrdiff_t>(index));
}

// ServerMessage{frame: Frame{seq, tick_monotonic_ns, padding}} of the size asked for. The
// padding is an unknown field, which handd_load's scan skips as it skips what it does not read.
const std::string& Fanout::encode(std::uint64_t seq, std::int64_t tick_ns) {
    v1::ServerMessage m;
    auto* f = m.mutable_frame();
    f->set_seq(seq);
    f->set_tick_monotonic_ns(tick_ns);
    frame_.clear();
    wire::appendDelimited(m, frame_);
    // The padding adds its tag (3 bytes) and length (2) and lengthens both length prefixes
    // by one: 8 bytes besides itself, within a byte or two of the size asked for.
    if (frame_.size() + 8 < args_.frame_bytes) {
        const std::size_t pad = args_.frame_bytes - frame_.size() - 8;
        f->GetReflection()->MutableUnknownFields(f)->AddLengthDelimited(15000, std::string(pad, 0));
        frame_.clear();
        wire::appendDelimited(m, frame_);
    }
    return frame_;
}

void Fanout::send(std::uint64_t seq, std::int64_t tick_ns) {
    const std::string& bytes = encode(seq, tick_ns);
    for (auto& cp : clients_) {
        Client& c = *cp;
        if (!c.subscribed || c.fd < 0)
            continue;
        if (c.interval_ns > 0) {
            if (tick_ns < c.next_due_ns)
                continue;
            // The first frame at once, then on the schedule from a phase of the client's own.
            c.next_due_ns = c.next_due_ns == 0
                                ? tick_ns + c.interval_ns - c.interval_ns / 8 + c.phase_ns
                                : std::max(c.next_due_ns + c.interval_ns,
                                           tick_ns + c.interval_ns - c.interval_ns / 8);
        }
        if (!c.rest.empty()) { // a frame half written goes first, whole, or nothing new does
            const ssize_t n =
                ::send(c.fd, c.rest.data(), c.rest.size(), MSG_DONTWAIT | MSG_NOSIGNAL);
            if (n > 0)
                c.rest.erase(0, static_cast<std::size_t>(n));
            if (!c.rest.empty()) {
                ++skipped_;
                continue;
            }
        }
        const ssize_t n = ::send(c.fd, bytes.data(), bytes.size(), MSG_DONTWAIT | MSG_NOSIGNAL);
        if (n <= 0) {
            ++skipped_;
            continue;
        }
        ++sent_;
        if (static_cast<std::size_t>(n) < bytes.size())
            c.rest.assign(bytes, static_cast<std::size_t>(n));
    }
}

} // namespace handd::floor
