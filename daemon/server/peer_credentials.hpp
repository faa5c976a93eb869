// Who is on the other end of a Unix socket (SO_PEERCRED), for Control authorisation.
#pragma once

#include <optional>
#include <string_view>

#include <sys/types.h>

namespace handd::server {

struct PeerCredentials {
    pid_t pid = 0;
    uid_t uid = 0;
    gid_t gid = 0;
};

std::optional<PeerCredentials> unixPeerCredentials(int fd);

// A local peer may control the daemon if it runs as the daemon's user or as root.
bool localPeerAuthorised(const PeerCredentials& peer);

// Compares without an early exit, so timing does not leak how much of a token matched.
bool tokenMatches(std::string_view presented, std::string_view expected);

} // namespace handd::server
