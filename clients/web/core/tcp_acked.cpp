// A WebSocket's SendPace against its socket: TCP_INFO's tcpi_bytes_acked, from the kernel's own
// struct (glibc's lags behind it), and SIOCOUTQ.
#include <cstddef>
#include <cstdint>

#include <linux/sockios.h>
#include <linux/tcp.h>
#include <netinet/in.h>
#include <sys/ioctl.h>
#include <sys/socket.h>

#include "clients/web/core/send_pace.hpp"

namespace handd::web {

namespace {

// What TCP acknowledged in all, and how long ago its last ack came (ms; the kernel's jiffies:
// 4 ms at HZ 250), so a loop time does not grow with how late the gateway looks.
bool bytesAcked(int fd, std::uint64_t& acked, std::int64_t& ago_ns) {
    tcp_info info{};
    socklen_t len = sizeof(info);
    if (::getsockopt(fd, IPPROTO_TCP, TCP_INFO, &info, &len) != 0 ||
        len < offsetof(tcp_info, tcpi_bytes_acked) + sizeof(info.tcpi_bytes_acked))
        return false;
    acked = info.tcpi_bytes_acked;
    ago_ns = static_cast<std::int64_t>(info.tcpi_last_ack_recv) * 1'000'000;
    return true;
}

} // namespace

bool roomOn(SendPace& pace, int fd, std::int64_t now_ns) {
    std::uint64_t acked = 0;
    std::int64_t ago = 0;
    return pace.onTheirWay() == 0 || !bytesAcked(fd, acked, ago) ||
           pace.mayWrite(acked, now_ns - ago);
}

void wroteOn(SendPace& pace, int fd, std::int64_t at_ns) {
    std::uint64_t acked = 0;
    std::int64_t ago = 0;
    int held = 0;
    if (bytesAcked(fd, acked, ago) && ::ioctl(fd, SIOCOUTQ, &held) == 0 && held >= 0)
        pace.wrote(acked + static_cast<std::uint64_t>(held), at_ns);
}

} // namespace handd::web
