// The uid behind a loopback TCP connection, as the kernel's socket table gives it.
// links: handd_os
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <optional>

#include "os/loopback_owner.hpp"

using handd::os::loopbackPeerUid;

namespace {

// A listener on `family`'s loopback address and an accepted connection from `uid` (-1: this
// process's own); the accepted socket, or -1 where the family has no loopback.
struct Accepted {
    int listener = -1, accepted = -1;
    ~Accepted() {
        if (accepted >= 0)
            close(accepted);
        if (listener >= 0)
            close(listener);
    }
};

void acceptFrom(int family, int as_uid, Accepted& out) {
    out.listener = socket(family, SOCK_STREAM | SOCK_CLOEXEC, 0);
    ASSERT_GE(out.listener, 0);
    sockaddr_storage addr{};
    socklen_t len = 0;
    if (family == AF_INET) {
        auto* in = reinterpret_cast<sockaddr_in*>(&addr);
        in->sin_family = AF_INET;
        in->sin_addr.s_addr = htonl(INADDR_LOOPBACK);
        len = sizeof(sockaddr_in);
    } else {
        auto* in6 = reinterpret_cast<sockaddr_in6*>(&addr);
        in6->sin6_family = AF_INET6;
        in6->sin6_addr = in6addr_loopback;
        len = sizeof(sockaddr_in6);
    }
    if (bind(out.listener, reinterpret_cast<sockaddr*>(&addr), len) != 0) {
        close(out.listener);
        out.listener = -1;
        return; // no such loopback here
    }
    ASSERT_EQ(listen(out.listener, 4), 0);
    ASSERT_EQ(getsockname(out.listener, reinterpret_cast<sockaddr*>(&addr), &len), 0);
    const pid_t child = fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
        if (as_uid >= 0 && (setgid(as_uid) != 0 || setuid(as_uid) != 0))
            _exit(3);
        const int fd = socket(family, SOCK_STREAM, 0);
        if (fd < 0 || connect(fd, reinterpret_cast<sockaddr*>(&addr), len) != 0)
            _exit(4);
        char byte = 0;
        (void)!read(fd, &byte, 1); // held open until the parent has asked
        _exit(0);
    }
    out.accepted = accept4(out.listener, nullptr, nullptr, SOCK_CLOEXEC);
    ASSERT_GE(out.accepted, 0);
}

std::optional<uid_t> ownerAndRelease(Accepted& a) {
    const std::optional<uid_t> uid = loopbackPeerUid(a.accepted);
    (void)!write(a.accepted, "x", 1);
    int status = 0;
    wait(&status);
    return uid;
}

} // namespace

TEST(LoopbackOwner, IsThisProcesssUidOverIpv4AndIpv6) {
    for (const int family : {AF_INET, AF_INET6}) {
        Accepted a;
        acceptFrom(family, -1, a);
        if (a.listener < 0)
            continue;
        const std::optional<uid_t> uid = ownerAndRelease(a);
        ASSERT_TRUE(uid.has_value()) << family;
        EXPECT_EQ(*uid, geteuid()) << family;
    }
}

TEST(LoopbackOwner, IsTheOtherUsersUid) {
    if (geteuid() != 0)
        GTEST_SKIP() << "needs root to connect as another uid";
    Accepted a;
    acceptFrom(AF_INET, 65534, a);
    const std::optional<uid_t> uid = ownerAndRelease(a);
    ASSERT_TRUE(uid.has_value());
    EXPECT_EQ(*uid, 65534u);
}

TEST(LoopbackOwner, IsNoneForAUnixSocket) {
    int pair[2];
    ASSERT_EQ(socketpair(AF_UNIX, SOCK_STREAM, 0, pair), 0);
    EXPECT_FALSE(loopbackPeerUid(pair[0]).has_value());
    close(pair[0]);
    close(pair[1]);
}
