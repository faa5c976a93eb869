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
    HandshakeTimeout,      // no Hello within handshake_timeout
    PartialMessageTimeout, // a message that did not complete within partial_message_timeout
    SlowConsumer,          // kept losing frames for slow_consumer_timeout
    Unread,                // LATEST: read nothing for latest_unread_timeout while frames were due
    TlsFailed,             // tls:// listener: the TLS handshake failed (not TLS, untrusted)
    Unauthorised,          // the read token was needed and not given
    RefusedUnanswered,     // refused while kMaxRefusing refusals were being told: closed at once
};

std::string_view reasonName(DisconnectReason reason);

} // namespace handd::server
