// A client's message bytes to a checked request: parsing and the checks made before a session
// acts on it (pure, so that the fuzz target tests the very code the sessions run).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "daemon/server/disconnect_reason.hpp"
#include "handd/v1/handd.pb.h"
#include "wire/framing.hpp"

namespace handd::server {

// Largest LoadScene the server passes on (docs/protocol.md); the runtime checks each object.
// The model's limit (model::bounds::kMaxSceneObjects), which this module does not see.
inline constexpr int kMaxSceneObjects = 16384;
// Longest client name kept (the rest is cut).
inline constexpr std::size_t kMaxClientName = 64;

struct ClientInput {
    enum class Kind {
        Hello,        // message.hello(): a first Hello of this major
        Control,      // message.control(): after Hello; `reply_error` set when refused unasked
        Ping,         // message.ping()
        FrameRead,    // message.frame_read(): after Hello
        SceneRequest, // message.scene_request() (minor 8): after Hello
        Ignored,      // a variant of a newer minor version
        Refused,      // Goodbye(reason, text) and close: `why` counts it
    };
    Kind kind = Kind::Ignored;
    v1::ClientMessage message;
    v1::GoodbyeReason reason = v1::GOODBYE_REASON_UNSPECIFIED;
    std::string text;
    DisconnectReason why = DisconnectReason::Malformed;
    std::string reply_error; // Control: refused before authorisation matters
};

// One whole message (its length prefix already taken off).
ClientInput decodeClientMessage(std::string_view bytes, bool hello_seen);

// The Goodbye for a framing error of DelimitedReader (TooLarge or BadLength).
ClientInput framingError(wire::ReadStatus status, std::uint64_t declared, std::size_t limit);

} // namespace handd::server
