// Names of disconnect reasons, as they appear in stats and logs.
#include "daemon/server/disconnect_reason.hpp"

namespace handd::server {

std::string_view reasonName(DisconnectReason reason) {
    switch (reason) {
    case DisconnectReason::PeerClosed:
        return "peer_closed";
    case DisconnectReason::ReadError:
        return "read_error";
    case DisconnectReason::WriteError:
        return "write_error";
    case DisconnectReason::WriteTimeout:
        return "write_timeout";
    case DisconnectReason::MessageTooLarge:
        return "message_too_large";
    case DisconnectReason::Malformed:
        return "malformed";
    case DisconnectReason::VersionMismatch:
        return "version_mismatch";
    case DisconnectReason::ProtocolViolation:
        return "protocol_violation";
    case DisconnectReason::ServerFull:
        return "server_full";
    case DisconnectReason::Shutdown:
        return "shutdown";
    case DisconnectReason::HandshakeTimeout:
        return "handshake_timeout";
    case DisconnectReason::PartialMessageTimeout:
        return "partial_message_timeout";
    case DisconnectReason::SlowConsumer:
        return "slow_consumer";
    case DisconnectReason::Unread:
        return "unread";
    case DisconnectReason::TlsFailed:
        return "tls_failed";
    case DisconnectReason::Unauthorised:
        return "unauthorised";
    case DisconnectReason::RefusedUnanswered:
        return "server_full_unanswered";
    }
    return "unknown";
}

} // namespace handd::server
