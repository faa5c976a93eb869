// A loopback TCP port for a test's daemon to listen on, outside the kernel's ephemeral range.
#pragma once

#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <random>
#include <stdexcept>

namespace handd::testing {

// Below the ephemeral range (32768 on, /proc/sys/net/ipv4/ip_local_port_range), so that no
// client socket of a test running beside this one is handed the port between this check and
// the daemon's bind (with CTest running several tests per core that happened). A port another
// test picked at the same moment is still possible: callers retry a daemon that could not bind.
inline int listenPort() {
    static std::mt19937 pick{std::random_device{}()};
    std::uniform_int_distribution<int> port(20000, 32767);
    for (int attempt = 0; attempt < 200; ++attempt) {
        const int candidate = port(pick);
        const int fd = socket(AF_INET, SOCK_STREAM, 0);
        if (fd < 0) {
            break;
        }
        sockaddr_in a{};
        a.sin_family = AF_INET;
        a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
        a.sin_port = htons(static_cast<std::uint16_t>(candidate));
        const bool free = bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof(a)) == 0;
        close(fd);
        if (free) {
            return candidate;
        }
    }
    throw std::runtime_error("no free loopback port in 20000-32767");
}

} // namespace handd::testing
