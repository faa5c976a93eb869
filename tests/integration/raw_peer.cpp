// Raw sockets for hostile-peer tests, and the daemon's memory and descriptors from /proc.
#include "tests/integration/raw_peer.hpp"

#include <filesystem>
#include <fstream>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include "wire/framing.hpp"

namespace handd::testing {

int connectTcp(int port, const std::string& source_ip) {
    const int fd = socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (fd < 0)
        return -1;
    sockaddr_in src{};
    src.sin_family = AF_INET;
    inet_pton(AF_INET, source_ip.c_str(), &src.sin_addr);
    sockaddr_in dst{};
    dst.sin_family = AF_INET;
    dst.sin_port = htons(static_cast<std::uint16_t>(port));
    dst.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (bind(fd, reinterpret_cast<sockaddr*>(&src), sizeof(src)) != 0 ||
        connect(fd, reinterpret_cast<sockaddr*>(&dst), sizeof(dst)) != 0) {
        close(fd);
        return -1;
    }
    return fd;
}

int connectUnix(const std::string& path) {
    const int fd = socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
    sockaddr_un a{};
    a.sun_family = AF_UNIX;
    std::snprintf(a.sun_path, sizeof(a.sun_path), "%s", path.c_str());
    if (connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof(a)) != 0) {
        close(fd);
        return -1;
    }
    return fd;
}

bool sendAll(int fd, std::string_view bytes) {
    while (!bytes.empty()) {
        const ssize_t n = send(fd, bytes.data(), bytes.size(), MSG_NOSIGNAL);
        if (n <= 0)
            return false;
        bytes.remove_prefix(static_cast<std::size_t>(n));
    }
    return true;
}

std::string delimited(const google::protobuf::MessageLite& message) {
    std::string out;
    wire::appendDelimited(message, out);
    return out;
}

std::string helloBytes(const std::string& name) {
    v1::ClientMessage m;
    m.mutable_hello()->set_protocol_major(1);
    m.mutable_hello()->set_client_name(name);
    m.mutable_hello()->mutable_subscription()->set_no_frames(true);
    return delimited(m);
}

Ending awaitEnding(int fd, std::chrono::steady_clock::time_point deadline) {
    Ending out;
    wire::DelimitedReader reader(1 << 20);
    char buf[8192];
    for (;;) {
        const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
            deadline - std::chrono::steady_clock::now());
        if (left.count() <= 0)
            return out;
        pollfd p{fd, POLLIN, 0};
        if (poll(&p, 1, static_cast<int>(left.count())) <= 0)
            continue;
        const ssize_t n = recv(fd, buf, sizeof(buf), 0);
        if (n <= 0) {
            out.closed = true;
            return out;
        }
        reader.append(buf, static_cast<std::size_t>(n));
        std::string_view message;
        while (reader.next(message) == wire::ReadStatus::Message) {
            v1::ServerMessage m;
            if (m.ParseFromArray(message.data(), static_cast<int>(message.size())) &&
                m.has_goodbye())
                out.goodbye = m.goodbye();
        }
    }
}

std::size_t rssKb(pid_t pid) {
    std::ifstream in("/proc/" + std::to_string(pid) + "/status");
    std::string line;
    while (std::getline(in, line))
        if (line.rfind("VmRSS:", 0) == 0)
            return std::stoul(line.substr(6));
    return 0;
}

std::size_t fdCount(pid_t pid) {
    std::size_t n = 0;
    std::error_code ec;
    for (auto it = std::filesystem::directory_iterator("/proc/" + std::to_string(pid) + "/fd", ec);
         !ec && it != std::filesystem::directory_iterator(); it.increment(ec))
        ++n;
    return n;
}

void raiseFileLimit() {
    rlimit lim{};
    getrlimit(RLIMIT_NOFILE, &lim);
    lim.rlim_cur = lim.rlim_max;
    setrlimit(RLIMIT_NOFILE, &lim);
}

} // namespace handd::testing
