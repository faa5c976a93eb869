// Listening sockets passed in by systemd (socket activation), each described as an endpoint.
#pragma once

#include <vector>

#include "daemon/server/server_config.hpp"

namespace handd::app {

// The sockets of $LISTEN_FDS (sd_listen_fds), when they are for this process: TCP ones
// (sd_is_socket_inet) and Unix ones (sd_is_socket_unix), stream and listening. Empty when
// systemd passed none. Throws config::ConfigError for a passed fd of another kind (a
// datagram socket, a FIFO): the socket unit is wrong. Unsets the variables, so children
// do not take the sockets for theirs.
std::vector<server::InheritedListener> listenersFromSystemd();

} // namespace handd::app
