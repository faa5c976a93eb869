// TCP_INFO's tcpi_min_rtt, from the kernel's own struct (glibc's lags behind it).
#include "daemon/server/link_delay.hpp"

#include <cstddef>

#include <linux/tcp.h>
#include <netinet/in.h>
#include <sys/socket.h>

namespace handd::server {

std::int64_t tcpMinRttNs(int fd) {
    tcp_info info{};
    socklen_t len = sizeof(info);
    if (::getsockopt(fd, IPPROTO_TCP, TCP_INFO, &info, &len) != 0 ||
        len < offsetof(tcp_info, tcpi_min_rtt) + sizeof(info.tcpi_min_rtt))
        return 0;
    return static_cast<std::int64_t>(info.tcpi_min_rtt) * 1000; // µs
}

} // namespace handd::server
