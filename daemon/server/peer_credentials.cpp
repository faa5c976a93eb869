// Unix-socket peer credentials and token comparison.
#include "daemon/server/peer_credentials.hpp"

#include <sys/socket.h>
#include <unistd.h>

namespace handd::server {

std::optional<PeerCredentials> unixPeerCredentials(int fd) {
    ucred cred{};
    socklen_t len = sizeof(cred);
    if (getsockopt(fd, SOL_SOCKET, SO_PEERCRED, &cred, &len) != 0 || len != sizeof(cred))
        return std::nullopt;
    return PeerCredentials{cred.pid, cred.uid, cred.gid};
}

bool localPeerAuthorised(const PeerCredentials& peer) {
    return peer.uid == 0 || peer.uid == geteuid();
}

bool tokenMatches(std::string_view presented, std::string_view expected) {
    if (expected.empty())
        return false;
    unsigned char diff = presented.size() == expected.size() ? 0 : 1;
    for (std::size_t i = 0; i < presented.size(); ++i)
        diff |= static_cast<unsigned char>(presented[i] ^ expected[i % expected.size()]);
    return diff == 0;
}

} // namespace handd::server
