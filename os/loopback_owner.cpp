// The uid that owns the other end of a loopback TCP connection, from the kernel's socket table.
#include "os/loopback_owner.hpp"

#include <cstring>

#include <linux/inet_diag.h>
#include <linux/netlink.h>
#include <linux/sock_diag.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

namespace handd::os {

namespace {

// The kernel's exact lookup finds a socket by its own (source, destination): the peer's
// socket has the peer's address as its source and ours as its destination. An IPv4 peer of an
// IPv6 socket (::ffff:127.x.y.z) is an AF_INET socket on its side.
bool fillId(const sockaddr_storage& peer, const sockaddr_storage& local, inet_diag_req_v2& req) {
    const auto v4 = [](const sockaddr_storage& a, __be32& addr, __be16& port) {
        if (a.ss_family == AF_INET) {
            const auto* in = reinterpret_cast<const sockaddr_in*>(&a);
            addr = in->sin_addr.s_addr;
            port = in->sin_port;
            return true;
        }
        const auto* in6 = reinterpret_cast<const sockaddr_in6*>(&a);
        if (a.ss_family != AF_INET6 || !IN6_IS_ADDR_V4MAPPED(&in6->sin6_addr))
            return false;
        std::memcpy(&addr, &in6->sin6_addr.s6_addr[12], 4);
        port = in6->sin6_port;
        return true;
    };
    __be32 peer4 = 0, local4 = 0;
    if (v4(peer, peer4, req.id.idiag_sport) && v4(local, local4, req.id.idiag_dport)) {
        req.sdiag_family = AF_INET;
        req.id.idiag_src[0] = peer4;
        req.id.idiag_dst[0] = local4;
        return true;
    }
    if (peer.ss_family != AF_INET6 || local.ss_family != AF_INET6)
        return false;
    const auto* p = reinterpret_cast<const sockaddr_in6*>(&peer);
    const auto* l = reinterpret_cast<const sockaddr_in6*>(&local);
    req.sdiag_family = AF_INET6;
    req.id.idiag_sport = p->sin6_port;
    req.id.idiag_dport = l->sin6_port;
    std::memcpy(req.id.idiag_src, &p->sin6_addr, sizeof(req.id.idiag_src));
    std::memcpy(req.id.idiag_dst, &l->sin6_addr, sizeof(req.id.idiag_dst));
    return true;
}

} // namespace

std::optional<uid_t> loopbackPeerUid(int fd) {
    sockaddr_storage peer{}, local{};
    socklen_t peer_len = sizeof(peer), local_len = sizeof(local);
    if (getpeername(fd, reinterpret_cast<sockaddr*>(&peer), &peer_len) != 0 ||
        getsockname(fd, reinterpret_cast<sockaddr*>(&local), &local_len) != 0)
        return std::nullopt;
    struct {
        nlmsghdr header;
        inet_diag_req_v2 body;
    } request{};
    if (!fillId(peer, local, request.body))
        return std::nullopt;
    request.header.nlmsg_len = sizeof(request);
    request.header.nlmsg_type = SOCK_DIAG_BY_FAMILY;
    request.header.nlmsg_flags = NLM_F_REQUEST;
    request.body.sdiag_protocol = IPPROTO_TCP;
    request.body.idiag_states = ~0u;
    request.body.id.idiag_cookie[0] = INET_DIAG_NOCOOKIE;
    request.body.id.idiag_cookie[1] = INET_DIAG_NOCOOKIE;

    const int nl = socket(AF_NETLINK, SOCK_DGRAM | SOCK_CLOEXEC, NETLINK_SOCK_DIAG);
    if (nl < 0)
        return std::nullopt;
    // The kernel answers at once; the bound only keeps an accept from ever waiting on it.
    const timeval wait{0, 100'000};
    setsockopt(nl, SOL_SOCKET, SO_RCVTIMEO, &wait, sizeof(wait));
    sockaddr_nl kernel{};
    kernel.nl_family = AF_NETLINK;
    std::optional<uid_t> uid;
    if (sendto(nl, &request, sizeof(request), 0, reinterpret_cast<sockaddr*>(&kernel),
               sizeof(kernel)) == static_cast<ssize_t>(sizeof(request))) {
        alignas(nlmsghdr) char reply[1024];
        const ssize_t n = recv(nl, reply, sizeof(reply), 0);
        const auto* h = reinterpret_cast<const nlmsghdr*>(reply);
        if (n > 0 && NLMSG_OK(h, static_cast<unsigned>(n)) &&
            h->nlmsg_type == SOCK_DIAG_BY_FAMILY &&
            h->nlmsg_len >= NLMSG_LENGTH(sizeof(inet_diag_msg)))
            uid = static_cast<const inet_diag_msg*>(NLMSG_DATA(h))->idiag_uid;
    }
    close(nl);
    return uid;
}

} // namespace handd::os
