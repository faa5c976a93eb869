// The Foxglove WebSocket protocol (foxglove.websocket.v1) as handd-web speaks it: its channels,
// their schemas, and the JSON messages of each side.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace google::protobuf {
class Descriptor;
}

namespace handd::web {

inline constexpr const char* kSubprotocol = "foxglove.websocket.v1";

// The channels every connection is advertised, in this order; their ids are these values.
enum class Channel : std::uint32_t {
    Frame = 1,   // handd.v1.Frame, newest first, at the subscriber's rate
    Scene = 2,   // foxglove.SceneUpdate of the same frames: hands, sensors, objects
    Event = 3,   // handd.v1.Event, every one, in order
    Status = 4,  // handd.v1.Status, about once a second
    Welcome = 5, // handd.v1.Welcome: the hand models and the scene, latched (sent on subscribe)
};
inline constexpr int kChannelCount = 5;
// Channels whose subscribers get only the newest message (the others get every one).
bool isLatest(Channel channel);
std::optional<Channel> channelFromId(std::uint64_t id);
const char* topicOf(Channel channel);

// The serialized google.protobuf.FileDescriptorSet of `type`'s file and every file it imports,
// imports first, as Foxglove's protobuf encoding wants a channel's schema; base64 of it.
std::string fileDescriptorSet(const google::protobuf::Descriptor& type);
std::string base64(std::string_view bytes);

// The server's JSON messages.
std::string serverInfoJson(const std::string& session_id);
std::string advertiseJson(); // every channel, schemas included (built once, then cached)
std::string statusJson(int level, std::string_view message); // 0 info, 1 warning, 2 error
// A status with an id (Foxglove shows one per id, until a removeStatus of it), and its removal.
std::string statusJson(int level, std::string_view message, std::string_view id);
std::string removeStatusJson(std::string_view id);
// The id of the status that says handd is down (a warning, removed when it is back).
inline constexpr const char* kLinkStatusId = "handd-link";

// What a client sent in a text message. Subscriptions may carry "maxRateHz", handd-web's
// extension (docs/web.md): at most that many messages a second on that subscription.
struct SubscribeItem {
    std::uint32_t id = 0;
    std::uint64_t channel_id = 0;
    double max_rate_hz = 0.0; // 0: every message the gateway has
    // "acked": true, handd-web's other extension: after each message the client sends
    // {"op":"ack","subscriptionId":ID} once it has taken it, and the gateway writes the next one
    // only then (one message in flight, whatever holds the rest: a browser's event queue).
    bool acked = false;
};
struct ClientOp {
    enum class Kind { Subscribe, Unsubscribe, Ack, Unsupported, Invalid } kind = Kind::Invalid;
    std::vector<SubscribeItem> subscribe;
    std::vector<std::uint32_t> unsubscribe; // Unsubscribe: the ids; Ack: the one id
    std::string error; // Invalid / Unsupported: what was wrong, for the status reply
    // The same for the log: never the client's own text (an op's name could be anything, the
    // viewer token pasted into it included), only handd-web's words, a Foxglove op's name and
    // a length.
    std::string loggable;
};
// At most kMaxItemsPerOp items per message; a message with more, bad JSON, a missing or
// mistyped field or an id beyond 32 bits is Invalid.
inline constexpr std::size_t kMaxItemsPerOp = 64;
ClientOp parseClientOp(std::string_view text);

// The binary Message Data header: opcode 0x01, subscription id (u32 LE), timestamp (u64 LE, ns).
inline constexpr std::size_t kMessageDataHeader = 13;
void messageDataHeader(std::uint8_t (&out)[kMessageDataHeader], std::uint32_t subscription,
                       std::uint64_t timestamp_ns);

} // namespace handd::web
