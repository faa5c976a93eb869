// Client side of the wire for the load tool: connect, Hello, and a scan of frames for timing.
#include "tests/bench/load/wire.hpp"

#include <cerrno>
#include <cstring>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include "handd/v1/handd.pb.h"
#include "wire/version.hpp"

namespace handd::load {
namespace {

// Protobuf wire cursor: just enough to walk fields and skip the ones not needed.
struct Cursor {
    const unsigned char* p;
    const unsigned char* end;
    bool ok = true;

    bool more() const { return ok && p < end; }
    std::uint64_t varint() {
        std::uint64_t v = 0;
        for (int shift = 0; shift < 64; shift += 7) {
            if (p >= end)
                break;
            const unsigned char b = *p++;
            v |= static_cast<std::uint64_t>(b & 0x7f) << shift;
            if (!(b & 0x80))
                return v;
        }
        ok = false;
        return 0;
    }
    std::string_view bytes() {
        const std::uint64_t n = varint();
        if (!ok || n > static_cast<std::uint64_t>(end - p)) {
            ok = false;
            return {};
        }
        std::string_view out(reinterpret_cast<const char*>(p), n);
        p += n;
        return out;
    }
    void skip(unsigned wire_type) {
        switch (wire_type) {
        case 0:
            varint();
            break;
        case 1:
            advance(8);
            break;
        case 2:
            bytes();
            break;
        case 5:
            advance(4);
            break;
        default:
            ok = false;
        }
    }
    void advance(std::size_t n) {
        if (n > static_cast<std::size_t>(end - p))
            ok = false;
        else
            p += n;
    }
};

Cursor cursor(std::string_view s) {
    const auto* b = reinterpret_cast<const unsigned char*>(s.data());
    return Cursor{b, b + s.size()};
}

void scanFrame(std::string_view msg, Scanned& out) {
    out.kind = Scanned::Frame;
    for (Cursor c = cursor(msg); c.more();) {
        const std::uint64_t tag = c.varint();
        if (tag == (1 << 3 | 0))
            out.seq = c.varint();
        else if (tag == (4 << 3 | 0))
            out.tick_monotonic_ns = static_cast<std::int64_t>(c.varint());
        else
            c.skip(tag & 7);
        if (!c.ok)
            out.kind = Scanned::Bad;
    }
}

void scanEvent(std::string_view msg, Scanned& out) {
    for (Cursor c = cursor(msg); c.more();) {
        const std::uint64_t tag = c.varint();
        if (tag != (4 << 3 | 2)) {
            c.skip(tag & 7);
            continue;
        }
        out.kind = Scanned::FramesDropped;
        for (Cursor d = cursor(c.bytes()); d.more();) {
            const std::uint64_t t = d.varint();
            if (t == (1 << 3 | 0))
                out.dropped = d.varint();
            else
                d.skip(t & 7);
        }
    }
}

} // namespace

int connectTo(const Target& target, int rcvbuf) {
    const int fd = ::socket(target.unix_socket ? AF_UNIX : AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (fd < 0)
        return -1;
    if (rcvbuf > 0 && !target.unix_socket)
        ::setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &rcvbuf, sizeof(rcvbuf));
    int rc;
    if (target.unix_socket) {
        sockaddr_un sa{};
        sa.sun_family = AF_UNIX;
        std::strncpy(sa.sun_path, target.path.c_str(), sizeof(sa.sun_path) - 1);
        rc = ::connect(fd, reinterpret_cast<sockaddr*>(&sa), sizeof(sa));
    } else {
        sockaddr_in sa{};
        sa.sin_family = AF_INET;
        sa.sin_port = htons(target.port);
        ::inet_pton(AF_INET, target.host.c_str(), &sa.sin_addr);
        rc = ::connect(fd, reinterpret_cast<sockaddr*>(&sa), sizeof(sa));
        const int one = 1;
        if (rc == 0)
            ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof(one));
    }
    if (rc != 0) {
        const int e = errno;
        ::close(fd);
        errno = e;
        return -1;
    }
    return fd;
}

std::string encodeHello(const std::string& name, const std::vector<int>& contents,
                        const Delivery& delivery) {
    v1::ClientMessage m;
    auto* hello = m.mutable_hello();
    hello->set_protocol_major(1);
    hello->set_protocol_minor(wire::kProtocolMinor);
    hello->set_client_name(name);
    auto* sub = hello->mutable_subscription();
    sub->set_delivery(delivery.every_frame ? v1::DELIVERY_EVERY_FRAME : v1::DELIVERY_LATEST);
    if (!delivery.every_frame)
        sub->set_max_rate_hz(delivery.max_rate_hz);
    sub->set_paced(delivery.paced);
    for (int c : contents)
        sub->add_contents(static_cast<v1::Content>(c));
    return *wire::encodeDelimited(m);
}

std::string encodeFrameRead(std::uint64_t seq) {
    v1::ClientMessage m;
    m.mutable_frame_read()->set_seq(seq);
    return *wire::encodeDelimited(m);
}

bool acknowledgeRead(int fd, const Delivery& delivery, std::uint64_t seq_before,
                     std::uint64_t last_seq) {
    return !delivery.paced || last_seq == seq_before || writeAll(fd, encodeFrameRead(last_seq));
}

bool writeAll(int fd, std::string_view bytes) {
    for (int tries = 0; !bytes.empty() && tries < 1000; ++tries) {
        const ssize_t n = ::send(fd, bytes.data(), bytes.size(), MSG_NOSIGNAL);
        if (n < 0 && errno == EINTR)
            continue;
        if (n <= 0)
            return false;
        bytes.remove_prefix(static_cast<std::size_t>(n));
    }
    return bytes.empty();
}

Scanned scanServerMessage(std::string_view msg) {
    Scanned out;
    out.bytes = msg.size();
    for (Cursor c = cursor(msg); c.more();) {
        const std::uint64_t tag = c.varint();
        if (tag == (2 << 3 | 2))
            scanFrame(c.bytes(), out);
        else if (tag == (3 << 3 | 2))
            scanEvent(c.bytes(), out);
        else if (tag == (6 << 3 | 2)) {
            c.bytes();
            out.kind = Scanned::Goodbye;
        } else
            c.skip(tag & 7);
        if (!c.ok)
            out.kind = Scanned::Bad;
    }
    return out;
}

} // namespace handd::load
