// TCP_INFO's tcpi_bytes_acked, from the kernel's own struct (glibc's lags behind it).
#include <cstddef>

#include <linux/tcp.h>
#include <netinet/in.h>
#include <sys/socket.h>

#include "clients/web/core/send_pace.hpp"

namespace handd::web {

bool tcpBytesAcked(int fd, std::uint64_t& acked) {
    tcp_info info{};
    socklen_t len = sizeof(info);
    if (::getsockopt(fd, IPPROTO_TCP, TCP_INFO, &info, &len) != 0 ||
        len < offsetof(tcp_info, tcpi_bytes_acked) + sizeof(info.tcpi_bytes_acked))
        return false;
    acked = info.tcpi_bytes_acked;
    return true;
}

} // namespace handd::web
