// Who a new connection is, for the limits: its IP (TCP; on loopback, the uid that owns the peer's
// socket) or its uid (Unix, SO_PEERCRED).
#include "daemon/server/peer_key.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>

#include "daemon/server/peer_credentials.hpp"
#include "os/loopback_owner.hpp"

namespace handd::server {

PeerKey peerKey(int fd, bool unix_peer, std::string& peer) {
    PeerKey key;
    key.unix_peer = unix_peer;
    if (unix_peer) {
        const auto cred = unixPeerCredentials(fd);
        if (!cred) {
            key.key = "uid ?";
            return key;
        }
        key.key = "uid " + std::to_string(cred->uid);
        key.own = localPeerAuthorised(*cred);
        peer += " (" + key.key + ")";
        return key;
    }
    sockaddr_storage ss{};
    socklen_t len = sizeof(ss);
    char text[INET6_ADDRSTRLEN] = "?";
    int port = 0;
    bool loopback = false;
    if (getpeername(fd, reinterpret_cast<sockaddr*>(&ss), &len) == 0) {
        if (ss.ss_family == AF_INET) {
            const auto* in = reinterpret_cast<const sockaddr_in*>(&ss);
            inet_ntop(AF_INET, &in->sin_addr, text, sizeof(text));
            port = ntohs(in->sin_port);
            loopback = (ntohl(in->sin_addr.s_addr) >> 24) == 127;
        } else if (ss.ss_family == AF_INET6) {
            const auto* in6 = reinterpret_cast<const sockaddr_in6*>(&ss);
            inet_ntop(AF_INET6, &in6->sin6_addr, text, sizeof(text));
            port = ntohs(in6->sin6_port);
            const auto* b = in6->sin6_addr.s6_addr;
            const bool v4_mapped = IN6_IS_ADDR_V4MAPPED(&in6->sin6_addr);
            loopback = IN6_IS_ADDR_LOOPBACK(&in6->sin6_addr) || (v4_mapped && b[12] == 127);
        }
    }
    peer = std::string(text) + ":" + std::to_string(port);
    key.loopback = loopback;
    if (!loopback) {
        key.key = text;
        return key;
    }
    // Every address of 127/8 (and ::1) is the same machine: any local user may bind any of
    // them, so for the per-peer limit they are one peer, not 16 million. That peer is each
    // local user, as on the Unix socket: so that one user's idle sessions cannot fill the
    // slots of another (root's handctl among them). Unknown (no netlink) is one peer for all.
    const std::optional<uid_t> uid = os::loopbackPeerUid(fd);
    key.key = uid ? "loopback uid " + std::to_string(*uid) : std::string("loopback");
    if (uid)
        peer += " (uid " + std::to_string(*uid) + ")";
    return key;
}

} // namespace handd::server
