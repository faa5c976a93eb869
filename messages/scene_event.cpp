// The SceneChanged event written around a scene encoded beforehand, off the loop.
#include "messages/scene_event.hpp"

#include "handd/v1/handd.pb.h"
#include "messages/frame_builder.hpp"

namespace handd::messages {

namespace {

// A field's key: its number and wire type (0: varint, 2: length-delimited).
std::uint64_t key(int number, unsigned wire_type) {
    return (static_cast<std::uint64_t>(number) << 3) | wire_type;
}

// Length-delimited field `number`: its key and its length.
void appendLengthKey(int number, std::size_t length, std::string& out) {
    wire::appendVarint(key(number, 2), out);
    wire::appendVarint(length, out);
}

std::size_t lengthFieldSize(int number, std::size_t length) {
    return wire::varintSize(key(number, 2)) + wire::varintSize(length) + length;
}

// A varint field; proto3 writes none for 0.
void appendVarintField(int number, std::uint64_t value, std::string& out) {
    if (value == 0)
        return;
    wire::appendVarint(key(number, 0), out);
    wire::appendVarint(value, out);
}

std::size_t varintFieldSize(int number, std::uint64_t value) {
    return value == 0 ? 0 : wire::varintSize(key(number, 0)) + wire::varintSize(value);
}

} // namespace

wire::SharedBytes encodeScene(std::span<const model::Object> objects) {
    v1::Scene scene;
    toProto(objects, scene);
    auto bytes = std::make_shared<std::string>();
    scene.SerializeToString(bytes.get());
    return bytes;
}

wire::SharedBytes encodeSceneChanged(const std::string& scene, std::uint64_t first_seq,
                                     std::int64_t monotonic_ns) {
    // Field numbers of handd.proto, in the order protobuf writes them (by number).
    constexpr int kServerMessageEvent = 3;
    constexpr int kEventMonotonicNs = 1;
    constexpr int kEventSceneChanged = 5;
    constexpr int kSceneChangedScene = 1;
    constexpr int kSceneChangedFirstSeq = 2;
    static_assert(v1::ServerMessage::kEventFieldNumber == kServerMessageEvent);
    static_assert(v1::Event::kMonotonicNsFieldNumber == kEventMonotonicNs);
    static_assert(v1::Event::kSceneChangedFieldNumber == kEventSceneChanged);
    static_assert(v1::SceneChanged::kSceneFieldNumber == kSceneChangedScene);
    static_assert(v1::SceneChanged::kFirstSeqFieldNumber == kSceneChangedFirstSeq);

    // int64 goes on the wire as its two's complement (ten bytes when negative).
    const auto ns = static_cast<std::uint64_t>(monotonic_ns);
    const std::size_t changed = lengthFieldSize(kSceneChangedScene, scene.size()) +
                                varintFieldSize(kSceneChangedFirstSeq, first_seq);
    const std::size_t event =
        varintFieldSize(kEventMonotonicNs, ns) + lengthFieldSize(kEventSceneChanged, changed);
    const std::size_t message = lengthFieldSize(kServerMessageEvent, event);

    auto bytes = std::make_shared<std::string>();
    bytes->reserve(wire::varintSize(message) + message);
    wire::appendVarint(message, *bytes);
    appendLengthKey(kServerMessageEvent, event, *bytes);
    appendVarintField(kEventMonotonicNs, ns, *bytes);
    appendLengthKey(kEventSceneChanged, changed, *bytes);
    appendLengthKey(kSceneChangedScene, scene.size(), *bytes);
    bytes->append(scene);
    appendVarintField(kSceneChangedFirstSeq, first_seq, *bytes);
    return bytes;
}

} // namespace handd::messages
