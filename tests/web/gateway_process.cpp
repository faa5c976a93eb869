// handd-web as a child process, and raw HTTP over a loopback socket.
#include "tests/web/gateway_process.hpp"
#include "tests/integration/daemon_process.hpp"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <utility>

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

namespace handd::testing {

GatewayProcess::GatewayProcess(const std::string& endpoint, std::vector<std::string> extra_args,
                               std::pair<unsigned long, unsigned long> nofile) {
    char tmpl[] = "/tmp/handd-web-XXXXXX";
    if (mkdtemp(tmpl) == nullptr)
        throw std::runtime_error("mkdtemp failed");
    dir_ = tmpl;
    // HANDD_WEB_TEST_BIN: another handd-web to run the tests against (an older build, to see
    // a test fail without its fix).
    const char* other = std::getenv("HANDD_WEB_TEST_BIN");
    std::vector<std::string> args = {other != nullptr && *other != '\0' ? other : HANDD_WEB_BIN,
                                     "--connect", endpoint, "--listen", "127.0.0.1:0"};
    args.insert(args.end(), extra_args.begin(), extra_args.end());
    int out[2];
    if (pipe2(out, O_CLOEXEC) != 0)
        throw std::runtime_error("pipe failed");
    const std::string err = dir_ + "/stderr.log";
    pid_ = fork();
    if (pid_ == 0) {
        prctl(PR_SET_PDEATHSIG, SIGKILL);
        dup2(out[1], 1);
        const int e = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
        if (e >= 0)
            dup2(e, 2);
        rlimit limit{};
        if ((nofile.first > 0 || nofile.second > 0) && getrlimit(RLIMIT_NOFILE, &limit) == 0) {
            if (nofile.second > 0)
                limit.rlim_max = nofile.second;
            if (nofile.first > 0)
                limit.rlim_cur = nofile.first;
            setrlimit(RLIMIT_NOFILE, &limit);
        }
        execChild(std::move(args));
    }
    ::close(out[1]);
    // The first line: "handd-web: page http[s]://127.0.0.1:PORT/ ...".
    std::string line;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (line.find('\n') == std::string::npos && std::chrono::steady_clock::now() < deadline) {
        pollfd p{out[0], POLLIN, 0};
        if (::poll(&p, 1, 100) <= 0)
            continue;
        char c[256];
        const ssize_t n = ::read(out[0], c, sizeof c);
        if (n <= 0)
            break;
        line.append(c, static_cast<std::size_t>(n));
    }
    ::close(out[0]);
    const auto at = line.find("://127.0.0.1:");
    if (at == std::string::npos || at < 4) {
        kill(pid_, SIGKILL);
        waitpid(pid_, nullptr, 0);
        pid_ = -1;
        throw std::runtime_error("handd-web printed no URL: '" + line + "' " + log());
    }
    tls_ = line.compare(at - 5, 5, "https") == 0;
    port_ = std::stoi(line.substr(at + 13));
}

GatewayProcess::~GatewayProcess() {
    stopChild(pid_, SIGTERM, 5000);
    std::remove((dir_ + "/stderr.log").c_str());
    ::rmdir(dir_.c_str());
}

std::string GatewayProcess::log() const {
    std::ifstream in(dir_ + "/stderr.log");
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

std::string httpExchange(int port, const std::string& request, int timeout_ms) {
    const int fd = rawConnect(port, 0);
    if (fd < 0)
        return {};
    (void)::send(fd, request.data(), request.size(), MSG_NOSIGNAL);
    std::string response;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
    while (std::chrono::steady_clock::now() < deadline) {
        pollfd p{fd, POLLIN, 0};
        if (::poll(&p, 1, 50) <= 0)
            continue;
        char buffer[65536];
        const ssize_t n = ::recv(fd, buffer, sizeof buffer, 0);
        if (n <= 0)
            break;
        response.append(buffer, static_cast<std::size_t>(n));
    }
    ::close(fd);
    return response;
}

std::string httpGet(int port, const std::string& target, const std::string& extra_headers,
                    int timeout_ms) {
    return httpExchange(port,
                        "GET " + target + " HTTP/1.1\r\nHost: 127.0.0.1\r\n" + extra_headers +
                            "Connection: close\r\n\r\n",
                        timeout_ms);
}

int rawConnect(int port, int receive_buffer) {
    const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (receive_buffer > 0)
        ::setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &receive_buffer, sizeof receive_buffer);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<std::uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
        ::close(fd);
        return -1;
    }
    return fd;
}

void sendAll(int fd, const std::string& bytes) {
    (void)::send(fd, bytes.data(), bytes.size(), MSG_NOSIGNAL);
}

// true when the server closed `fd` (EOF or reset) within `ms`, whatever it sent before.
bool closedByServer(int fd, int ms) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(ms);
    char buffer[65536];
    while (std::chrono::steady_clock::now() < deadline) {
        pollfd p{fd, POLLIN, 0};
        if (::poll(&p, 1, 50) <= 0)
            continue;
        const ssize_t n = ::recv(fd, buffer, sizeof buffer, 0);
        if (n <= 0)
            return true;
    }
    return false;
}

int httpStatus(const std::string& response) {
    if (response.rfind("HTTP/1.1 ", 0) != 0 || response.size() < 12)
        return 0;
    return std::stoi(response.substr(9, 3));
}

std::string httpBody(const std::string& response) {
    const auto at = response.find("\r\n\r\n");
    return at == std::string::npos ? std::string() : response.substr(at + 4);
}

} // namespace handd::testing
