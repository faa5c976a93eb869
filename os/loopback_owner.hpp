// The uid that owns the other end of a loopback TCP connection, from the kernel's socket table.
#pragma once

#include <optional>

#include <sys/types.h>

namespace handd::os {

// `fd`: an accepted TCP connection whose peer is on this machine (127/8, ::1). Asks the kernel
// (NETLINK_SOCK_DIAG, what `ss -e` shows) for the peer's socket by its four-tuple and gives
// the uid that made it; none when the kernel does not say (no netlink, the peer gone).
std::optional<uid_t> loopbackPeerUid(int fd);

} // namespace handd::os
