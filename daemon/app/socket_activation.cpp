// Listening sockets passed in by systemd (socket activation), each described as an endpoint.
#include "daemon/app/socket_activation.hpp"

#include <cstdlib>
#include <string>

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <systemd/sd-daemon.h>

#include "config/config_error.hpp"
#include "daemon/log/log.hpp"

namespace handd::app {
namespace {

// The endpoint a bound socket is at, as the server's logs and status name endpoints.
wire::Endpoint describe(int fd, bool is_unix) {
    sockaddr_storage ss{};
    socklen_t len = sizeof(ss);
    getsockname(fd, reinterpret_cast<sockaddr*>(&ss), &len);
    if (is_unix) {
        const auto* un = reinterpret_cast<const sockaddr_un*>(&ss);
        const std::size_t max =
            len > offsetof(sockaddr_un, sun_path) ? len - offsetof(sockaddr_un, sun_path) : 0;
        std::string path(un->sun_path, strnlen(un->sun_path, max));
        if (path.empty() && max > 1) // abstract socket: "@name"
            path = "@" + std::string(un->sun_path + 1, max - 1);
        return wire::Endpoint::unix(path);
    }
    char host[INET6_ADDRSTRLEN] = {};
    std::uint16_t port = 0;
    if (ss.ss_family == AF_INET) {
        const auto* in = reinterpret_cast<const sockaddr_in*>(&ss);
        inet_ntop(AF_INET, &in->sin_addr, host, sizeof(host));
        port = ntohs(in->sin_port);
    } else {
        const auto* in6 = reinterpret_cast<const sockaddr_in6*>(&ss);
        inet_ntop(AF_INET6, &in6->sin6_addr, host, sizeof(host));
        port = ntohs(in6->sin6_port);
    }
    return wire::Endpoint::tcp(host, port);
}

} // namespace

std::vector<server::InheritedListener> listenersFromSystemd() {
    char** names = nullptr;
    const int n = sd_listen_fds_with_names(1, &names);
    std::vector<server::InheritedListener> out;
    if (n <= 0)
        return out;
    std::string bad;
    for (int i = 0; i < n; ++i) {
        const int fd = SD_LISTEN_FDS_START + i;
        const std::string name = names != nullptr && names[i] != nullptr ? names[i] : "unknown";
        // Not inherited any further: a child started later has no business with them.
        fcntl(fd, F_SETFD, FD_CLOEXEC);
        const bool tcp = sd_is_socket_inet(fd, AF_UNSPEC, SOCK_STREAM, 1, 0) > 0;
        const bool unix_socket = !tcp && sd_is_socket_unix(fd, SOCK_STREAM, 1, nullptr, 0) > 0;
        if (!tcp && !unix_socket) {
            bad += (bad.empty() ? "" : ", ") + std::string("fd ") + std::to_string(fd) + " (" +
                   name + ")";
            continue;
        }
        server::InheritedListener listener{fd, describe(fd, unix_socket)};
        log::app().info("socket activation: fd {} ({}) is {}", fd, name,
                        listener.endpoint.toString());
        out.push_back(std::move(listener));
    }
    if (names != nullptr) {
        for (int i = 0; i < n; ++i)
            std::free(names[i]);
        std::free(names);
    }
    if (!bad.empty())
        throw config::ConfigError("socket activation: " + bad +
                                  ": expected listening stream sockets (ListenStream= in the "
                                  "socket unit)");
    return out;
}

} // namespace handd::app
