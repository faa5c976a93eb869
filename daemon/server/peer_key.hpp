// Who a new connection is, for the limits: its IP (TCP) or its uid (Unix, SO_PEERCRED).
#pragma once

#include <string>

#include "daemon/server/admission.hpp"

namespace handd::server {

// `peer` is the endpoint text on entry; for TCP it becomes "IP:PORT", for Unix it gains the uid.
PeerKey peerKey(int fd, bool unix_peer, std::string& peer);

} // namespace handd::server
