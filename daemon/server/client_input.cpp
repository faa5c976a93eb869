// A client's message bytes to a checked request: parsing and the checks made before a session
// acts on it.
#include "daemon/server/client_input.hpp"

namespace handd::server {
namespace {

ClientInput refused(v1::GoodbyeReason reason, std::string text, DisconnectReason why) {
    ClientInput in;
    in.kind = ClientInput::Kind::Refused;
    in.reason = reason;
    in.text = std::move(text);
    in.why = why;
    return in;
}

std::string controlProblem(const v1::Control& control) {
    if (control.command_case() == v1::Control::COMMAND_NOT_SET)
        return "control without a command";
    if (control.has_load_scene() && control.load_scene().objects_size() > kMaxSceneObjects)
        return "scene has more than " + std::to_string(kMaxSceneObjects) + " objects";
    return {};
}

} // namespace

ClientInput decodeClientMessage(std::string_view bytes, bool hello_seen) {
    ClientInput in;
    if (!in.message.ParseFromArray(bytes.data(), static_cast<int>(bytes.size())))
        return refused(v1::GOODBYE_REASON_MALFORMED,
                       "could not parse a ClientMessage of " + std::to_string(bytes.size()) +
                           " bytes",
                       DisconnectReason::Malformed);
    switch (in.message.msg_case()) {
    case v1::ClientMessage::kHello: {
        if (hello_seen)
            return refused(v1::GOODBYE_REASON_PROTOCOL_VIOLATION, "second Hello",
                           DisconnectReason::ProtocolViolation);
        const auto major = in.message.hello().protocol_major();
        if (major != v1::PROTOCOL_MAJOR_V1)
            return refused(v1::GOODBYE_REASON_VERSION_MISMATCH,
                           "this server speaks protocol major 1 (handd.v1); the client asked for " +
                               std::to_string(major),
                           DisconnectReason::VersionMismatch);
        auto& name = *in.message.mutable_hello()->mutable_client_name();
        if (name.size() > kMaxClientName)
            name.resize(kMaxClientName);
        in.kind = ClientInput::Kind::Hello;
        return in;
    }
    case v1::ClientMessage::kPing:
        in.kind = ClientInput::Kind::Ping;
        return in;
    case v1::ClientMessage::kFrameRead:
        if (!hello_seen)
            return refused(v1::GOODBYE_REASON_PROTOCOL_VIOLATION, "send Hello before FrameRead",
                           DisconnectReason::ProtocolViolation);
        in.kind = ClientInput::Kind::FrameRead;
        return in;
    case v1::ClientMessage::kSceneRequest:
        if (!hello_seen)
            return refused(v1::GOODBYE_REASON_PROTOCOL_VIOLATION, "send Hello before SceneRequest",
                           DisconnectReason::ProtocolViolation);
        in.kind = ClientInput::Kind::SceneRequest;
        return in;
    case v1::ClientMessage::kControl:
        if (!hello_seen)
            return refused(v1::GOODBYE_REASON_PROTOCOL_VIOLATION, "send Hello before Control",
                           DisconnectReason::ProtocolViolation);
        in.kind = ClientInput::Kind::Control;
        in.reply_error = controlProblem(in.message.control());
        return in;
    default:
        in.kind = ClientInput::Kind::Ignored;
        return in;
    }
}

ClientInput framingError(wire::ReadStatus status, std::uint64_t declared, std::size_t limit) {
    if (status == wire::ReadStatus::TooLarge)
        return refused(v1::GOODBYE_REASON_MESSAGE_TOO_LARGE,
                       "message of " + std::to_string(declared) + " bytes exceeds the limit of " +
                           std::to_string(limit),
                       DisconnectReason::MessageTooLarge);
    return refused(v1::GOODBYE_REASON_MALFORMED, "length prefix is not a valid varint",
                   DisconnectReason::Malformed);
}

} // namespace handd::server
