// handd-web under a flood of TLS handshakes that never start (the auditor's lockout): another
// local user holds hundreds of silent connections, reopening each the gateway closes, while
// the viewer with the token signs in; every sign-in gets through. Another user's flood needs
// root (setuid); without it the test is skipped (tests/unit/web/test_admission.cpp checks the
// bounds themselves).
#include <algorithm>
#include <chrono>
#include <thread>
#include <vector>

#include <fcntl.h>
#include <grp.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include "tests/web/tls_fixture.hpp"

namespace handd::testing {
namespace {

// In a child as uid 65534: `count` connections to 127.0.0.1:`port` that send nothing, each
// reopened when the gateway closes it, for `seconds`.
pid_t floodAsNobody(int port, int count, int seconds) {
    const pid_t pid = ::fork();
    if (pid != 0)
        return pid;
    if (::setgroups(0, nullptr) != 0 || ::setgid(65534) != 0 || ::setuid(65534) != 0)
        ::_exit(3);
    const rlimit files{static_cast<rlim_t>(count + 64), static_cast<rlim_t>(count + 64)};
    ::setrlimit(RLIMIT_NOFILE, &files);
    sockaddr_in to{};
    to.sin_family = AF_INET;
    to.sin_port = htons(static_cast<std::uint16_t>(port));
    to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    auto open = [&] {
        const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK, 0);
        if (fd >= 0)
            (void)::connect(fd, reinterpret_cast<const sockaddr*>(&to), sizeof to);
        return fd;
    };
    std::vector<pollfd> fds(static_cast<std::size_t>(count));
    for (auto& p : fds)
        p = {open(), POLLIN, 0};
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(seconds);
    while (std::chrono::steady_clock::now() < end) {
        if (::poll(fds.data(), fds.size(), 100) <= 0)
            continue;
        for (auto& p : fds)
            if (p.revents != 0) { // closed by the gateway (or refused): again
                ::close(p.fd);
                p = {open(), POLLIN, 0};
            }
    }
    ::_exit(0);
}

// The auditor's scenario, scaled down: 400 silent connections from uid 65534 against a gateway
// of 200 viewers' slots and a 5 s handshake deadline, so that without per-peer bounds the flood
// holds every slot; the viewer (root) signs in 8 times, 1 s apart, and gets in every time.
TEST_F(WebTls, AnotherUsersFloodOfSilentHandshakesLocksNoViewerOut) {
    if (::geteuid() != 0)
        GTEST_SKIP() << "another local user's flood needs root (setuid 65534)";
    GatewayProcess gateway(daemon_->unix(), {"--tls-cert", pki_->cert, "--tls-key", pki_->key,
                                             "--viewer-token-file", pki_->dir + "/viewer.token",
                                             "--require-viewer-token", "--max-connections", "200"});
    ASSERT_EQ(httpStatus(signIn(gateway.port(), kViewerToken, trusted())), 303);
    const pid_t flood = floodAsNobody(gateway.port(), 400, 14);
    ASSERT_GT(flood, 0);
    std::this_thread::sleep_for(std::chrono::seconds(2));
    int signed_in = 0;
    std::string last;
    for (int i = 0; i < 8; ++i) {
        try {
            last = signIn(gateway.port(), kViewerToken, trusted());
        } catch (const std::exception& e) {
            last = e.what();
        }
        signed_in += httpStatus(last) == 303;
        std::this_thread::sleep_for(std::chrono::seconds(1));
    }
    ::kill(flood, SIGKILL);
    int status = 0;
    ::waitpid(flood, &status, 0);
    const std::string log = gateway.log();
    EXPECT_EQ(signed_in, 8) << "last: " << last.substr(0, 200) << "\n" << log.substr(0, 3000);
    // The flood's surplus was closed at accept, counted, and the log said so a few times only.
    EXPECT_NE(log.find("too many TLS handshakes in progress from one peer: loopback uid 65534 "
                       "(16 per peer)"),
              std::string::npos)
        << log.substr(0, 3000);
    EXPECT_LT(std::count(log.begin(), log.end(), '\n'), 200) << log.substr(0, 3000);
}

} // namespace
} // namespace handd::testing
