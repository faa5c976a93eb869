// A TCP connection's round trip without its queues, as the kernel measured it.
#pragma once

#include <cstdint>

namespace handd::server {

// TCP_INFO's minimum RTT (ns) of the connection on `fd` (the kernel's windowed minimum: the
// path's delay, not the queues a slow link builds); 0 when the socket says none (a Unix
// socket, an old kernel).
std::int64_t tcpMinRttNs(int fd);

} // namespace handd::server
