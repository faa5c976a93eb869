// Who a new connection is, for the limits: its IP (TCP) or its uid (Unix, SO_PEERCRED).
#include "daemon/server/peer_key.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>

#include "daemon/server/peer_credentials.hpp"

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
    if (getpeername(fd, reinterpret_cast<sockaddr*>(&ss), &len) == 0) {
        if (ss.ss_family == AF_INET) {
            const auto* in = reinterpret_cast<const sockaddr_in*>(&ss);
            inet_ntop(AF_INET, &in->sin_addr, text, sizeof(text));
            port = ntohs(in->sin_port);
        } else if (ss.ss_family == AF_INET6) {
            const auto* in6 = reinterpret_cast<const sockaddr_in6*>(&ss);
            inet_ntop(AF_INET6, &in6->sin6_addr, text, sizeof(text));
            port = ntohs(in6->sin6_port);
        }
    }
    key.key = text;
    peer = key.key + ":" + std::to_string(port);
    return key;
}

} // namespace handd::server
