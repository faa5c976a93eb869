// The listening sockets: binding (and claiming a stale Unix path), adoption, accepting.
#include "daemon/server/acceptors.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <system_error>

#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include "daemon/log/log.hpp"
#include "daemon/server/server.hpp"

namespace handd::server {

namespace {

// The socket's folder decides who may replace the socket (and so catch the token a client
// sends): only the daemon's uid or root may own it, and only with the sticky bit may others
// write to it. Made when missing, like systemd's RuntimeDirectory=, traversable by the group
// that may connect (docs/service.md) and no one else.
void checkUnixFolder(const std::string& path) {
    const std::filesystem::path parent =
        std::filesystem::absolute(std::filesystem::path(path)).parent_path();
    struct stat st {};
    if (::stat(parent.c_str(), &st) != 0) {
        if (errno != ENOENT)
            throw UnsafeSocketFolder("listen unix:" + path + ": its folder " + parent.string() +
                                     ": " + std::strerror(errno));
        std::error_code ec;
        std::filesystem::create_directories(parent, ec);
        if (!ec)
            std::filesystem::permissions(parent, std::filesystem::perms(kSocketFolderMode), ec);
        if (ec)
            throw UnsafeSocketFolder("listen unix:" + path + ": cannot create " + parent.string() +
                                     ": " + ec.message());
        return;
    }
    if (!S_ISDIR(st.st_mode))
        throw UnsafeSocketFolder("listen unix:" + path + ": " + parent.string() +
                                 " is not a folder");
    const uid_t me = ::geteuid();
    if (st.st_uid != me && st.st_uid != 0)
        throw UnsafeSocketFolder("listen unix:" + path + ": its folder " + parent.string() +
                                 " is owned by uid " + std::to_string(st.st_uid) +
                                 ", neither the daemon's (" + std::to_string(me) +
                                 ") nor root: that user could replace the socket; use a folder "
                                 "of the daemon's own, such as /run/handd");
    if ((st.st_mode & (S_IWGRP | S_IWOTH)) != 0 && (st.st_mode & S_ISVTX) == 0)
        throw UnsafeSocketFolder("listen unix:" + path + ": its folder " + parent.string() +
                                 " is writable by " +
                                 ((st.st_mode & S_IWOTH) != 0 ? "everyone" : "its group") +
                                 " without the sticky bit: they could replace the socket");
}

// A Unix socket path left by a dead daemon is removed; one a live daemon answers on is not.
void claimUnixPath(const std::string& path) {
    checkUnixFolder(path);
    std::error_code ec;
    if (!std::filesystem::exists(std::filesystem::symlink_status(path, ec)))
        return;
    if (!std::filesystem::is_socket(std::filesystem::symlink_status(path, ec)))
        throw std::runtime_error("listen unix:" + path + ": the path exists and is not a socket");
    asio::io_context probe_io;
    asio::local::stream_protocol::socket probe(probe_io);
    probe.connect(asio::local::stream_protocol::endpoint(path), ec);
    if (!ec)
        throw std::runtime_error("listen unix:" + path + ": another server is answering there");
    std::filesystem::remove(path, ec);
}

bool isLoopback(const Acceptors::Protocol::endpoint& ep) {
    const auto* sa = reinterpret_cast<const sockaddr*>(ep.data());
    if (sa->sa_family == AF_INET)
        return (ntohl(reinterpret_cast<const sockaddr_in*>(sa)->sin_addr.s_addr) >> 24) == 127;
    if (sa->sa_family == AF_INET6) {
        const auto& a6 = reinterpret_cast<const sockaddr_in6*>(sa)->sin6_addr;
        return IN6_IS_ADDR_LOOPBACK(&a6);
    }
    return true;
}

// The port a TCP acceptor bound to 0 really got.
std::uint16_t boundPort(int fd) {
    sockaddr_storage ss{};
    socklen_t len = sizeof(ss);
    getsockname(fd, reinterpret_cast<sockaddr*>(&ss), &len);
    if (ss.ss_family == AF_INET)
        return ntohs(reinterpret_cast<sockaddr_in*>(&ss)->sin_port);
    if (ss.ss_family == AF_INET6)
        return ntohs(reinterpret_cast<sockaddr_in6*>(&ss)->sin6_port);
    return 0;
}

} // namespace

Acceptors::Acceptors(asio::io_context& io, const ServerConfig& config, OnAccepted on_accepted)
    : io_(io)
    , config_(config)
    , on_accepted_(std::move(on_accepted)) {}

void Acceptors::bind(const wire::Endpoint& ep) {
    try {
        Protocol::endpoint generic;
        wire::Endpoint actual = ep;
        if (ep.kind == wire::Endpoint::Tcp) {
            asio::ip::tcp::resolver resolver(io_);
            auto results = resolver.resolve(ep.host, std::to_string(ep.port),
                                            asio::ip::tcp::resolver::passive);
            generic = Protocol::endpoint(results.begin()->endpoint());
        } else {
            claimUnixPath(ep.path);
            generic = Protocol::endpoint(asio::local::stream_protocol::endpoint(ep.path));
        }
        asio::basic_socket_acceptor<Protocol> acceptor(io_);
        acceptor.open(generic.protocol());
        if (ep.kind == wire::Endpoint::Tcp)
            acceptor.set_option(asio::socket_base::reuse_address(true));
        acceptor.bind(generic);
        // Before listen(): no one connects to it with the umask's mode meanwhile.
        if (ep.kind == wire::Endpoint::Unix && ::chmod(ep.path.c_str(), kSocketMode) != 0)
            throw std::system_error(errno, std::generic_category(), "chmod");
        acceptor.listen();
        if (ep.kind == wire::Endpoint::Tcp)
            actual.port = boundPort(acceptor.native_handle());
        log::server().info("listening on {}", actual.toString());
        if (ep.kind == wire::Endpoint::Unix)
            own_paths_.push_back(ep.path);
        if (ep.kind == wire::Endpoint::Tcp && !isLoopback(generic) && !ep.tls)
            log::server().warn(
                "listening on {} beyond loopback without TLS: anyone on the network path can "
                "read the frames{}; listen on tls:// instead (docs/service.md)",
                actual.toString(),
                config_.auth_token.empty() ? "" : " and the control token clients send");
        else if (ep.kind == wire::Endpoint::Tcp && !isLoopback(generic) &&
                 config_.read_token.empty())
            log::server().info("listening on {} beyond loopback: any host that reaches it may "
                               "stream frames (no server.read_token_file)",
                               actual.toString());
        bound_.push_back(actual);
        acceptors_.push_back(Acceptor{std::move(acceptor), actual});
    } catch (const std::system_error& e) {
        throw std::runtime_error("listen " + ep.toString() + ": " + e.code().message());
    }
}

void Acceptors::adopt(const InheritedListener& listener) {
    sockaddr_storage ss{};
    socklen_t len = sizeof(ss);
    if (getsockname(listener.fd, reinterpret_cast<sockaddr*>(&ss), &len) != 0)
        throw std::runtime_error("inherited socket " + listener.endpoint.toString() + ": " +
                                 std::error_code(errno, std::generic_category()).message());
    const int protocol = ss.ss_family == AF_UNIX ? 0 : IPPROTO_TCP;
    asio::basic_socket_acceptor<Protocol> acceptor(io_);
    std::error_code ec;
    acceptor.assign(Protocol(ss.ss_family, protocol), listener.fd, ec);
    if (ec)
        throw std::runtime_error("inherited socket " + listener.endpoint.toString() + ": " +
                                 ec.message());
    log::server().info("listening on {} (socket passed in)", listener.endpoint.toString());
    bound_.push_back(listener.endpoint);
    acceptors_.push_back(Acceptor{std::move(acceptor), listener.endpoint});
}

void Acceptors::start() {
    for (auto& a : acceptors_)
        accept(a);
}

void Acceptors::close() {
    closed_ = true;
    for (auto& a : acceptors_) {
        std::error_code ignored;
        a.acceptor.close(ignored);
    }
}

void Acceptors::removePaths() {
    for (const auto& path : own_paths_) {
        std::error_code ignored;
        std::filesystem::remove(path, ignored);
    }
}

void Acceptors::accept(Acceptor& a) {
    a.acceptor.async_accept([this, &a](std::error_code ec, Protocol::socket socket) {
        if (ec == asio::error::operation_aborted || closed_)
            return;
        if (ec) {
            // Out of descriptors and the like: say so, pause, keep serving.
            log::server().error("accept on {}: {}", a.endpoint.toString(), ec.message());
            auto timer = std::make_shared<asio::steady_timer>(io_, std::chrono::milliseconds(100));
            timer->async_wait([this, &a, timer](std::error_code) { accept(a); });
            return;
        }
        onAccepted(a, std::move(socket));
        accept(a);
    });
}

void Acceptors::onAccepted(const Acceptor& a, Protocol::socket socket) {
    if (a.endpoint.kind != wire::Endpoint::Unix) {
        int one = 1;
        setsockopt(socket.native_handle(), IPPROTO_TCP, TCP_NODELAY, &one, sizeof(one));
    }
    if (config_.send_buffer_bytes > 0) {
        const int bytes = static_cast<int>(config_.send_buffer_bytes);
        setsockopt(socket.native_handle(), SOL_SOCKET, SO_SNDBUF, &bytes, sizeof(bytes));
    }
    on_accepted_(std::move(socket), a.endpoint);
}

} // namespace handd::server
