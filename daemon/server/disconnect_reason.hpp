// Why a session ended, as counted in ServerStats::disconnects.
#pragma once

#include <string_view>

namespace handd::server {

enum class DisconnectReason {
    PeerClosed,
    ReadError,
    WriteError,
    WriteTimeout,
    MessageTooLarge,
    Malformed,
    VersionMismatch,
    ProtocolViolation,
    ServerFull,
    Shutdown,
};

std::string_view reasonName(DisconnectReason reason);

} // namespace handd::server
