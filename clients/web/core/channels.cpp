// Channel table, schemas and the JSON side of foxglove.websocket.v1.
#include "clients/web/core/channels.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include <foxglove/scene_update.pb.h>
#include <google/protobuf/descriptor.pb.h>
#include <nlohmann/json.hpp>

#include "handd/v1/handd.pb.h"

namespace handd::web {

namespace {

using google::protobuf::FileDescriptor;
using nlohmann::json;

struct ChannelInfo {
    Channel channel;
    const char* topic;
    const google::protobuf::Descriptor* type;
};

const ChannelInfo* channelTable() {
    static const ChannelInfo table[kChannelCount] = {
        {Channel::Frame, "/handd/frame", v1::Frame::descriptor()},
        {Channel::Scene, "/handd/scene", foxglove::SceneUpdate::descriptor()},
        {Channel::Event, "/handd/event", v1::Event::descriptor()},
        {Channel::Status, "/handd/status", v1::Status::descriptor()},
        {Channel::Welcome, "/handd/welcome", v1::Welcome::descriptor()},
    };
    return table;
}

void addFile(const FileDescriptor* file, std::set<const FileDescriptor*>& seen,
             google::protobuf::FileDescriptorSet& set) {
    if (!seen.insert(file).second)
        return;
    for (int i = 0; i < file->dependency_count(); ++i)
        addFile(file->dependency(i), seen, set);
    file->CopyTo(set.add_file());
}

// A JSON number that is a whole number in [0, max].
std::optional<std::uint64_t> wholeNumber(const json& v, std::uint64_t max) {
    if (v.is_number_unsigned())
        return v.get<std::uint64_t>() <= max ? std::optional(v.get<std::uint64_t>()) : std::nullopt;
    if (v.is_number_float()) {
        const double d = v.get<double>();
        if (d >= 0.0 && d <= static_cast<double>(max) && std::floor(d) == d)
            return static_cast<std::uint64_t>(d);
    }
    return std::nullopt;
}

ClientOp invalid(std::string why) {
    ClientOp op;
    op.kind = ClientOp::Kind::Invalid;
    op.error = std::move(why);
    op.loggable = op.error; // handd-web's own words alone
    return op;
}

// The client ops of foxglove.websocket.v1 that handd-web does not take: the log names these;
// any other op name is the client's text, and the log gives its length alone.
bool foxgloveOp(std::string_view name) {
    static constexpr std::string_view kOps[] = {"clientAdvertise",
                                                "clientUnadvertise",
                                                "getParameters",
                                                "setParameters",
                                                "subscribeParameterUpdates",
                                                "unsubscribeParameterUpdates",
                                                "subscribeConnectionGraph",
                                                "unsubscribeConnectionGraph",
                                                "fetchAsset",
                                                "serviceCallRequest"};
    return std::find(std::begin(kOps), std::end(kOps), name) != std::end(kOps);
}

} // namespace

bool isLatest(Channel channel) {
    return channel != Channel::Event;
}

std::optional<Channel> channelFromId(std::uint64_t id) {
    if (id < 1 || id > kChannelCount)
        return std::nullopt;
    return static_cast<Channel>(id);
}

const char* topicOf(Channel channel) {
    return channelTable()[static_cast<int>(channel) - 1].topic;
}

std::string fileDescriptorSet(const google::protobuf::Descriptor& type) {
    google::protobuf::FileDescriptorSet set;
    std::set<const FileDescriptor*> seen;
    addFile(type.file(), seen, set);
    return set.SerializeAsString();
}

std::string base64(std::string_view bytes) {
    static constexpr char kAlphabet[] =
        "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    out.reserve((bytes.size() + 2) / 3 * 4);
    std::size_t i = 0;
    for (; i + 2 < bytes.size(); i += 3) {
        const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) |
                           (static_cast<unsigned char>(bytes[i + 1]) << 8) |
                           static_cast<unsigned char>(bytes[i + 2]);
        for (int s = 18; s >= 0; s -= 6)
            out.push_back(kAlphabet[(v >> s) & 63]);
    }
    if (i < bytes.size()) {
        unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
        if (i + 1 < bytes.size())
            v |= static_cast<unsigned char>(bytes[i + 1]) << 8;
        out.push_back(kAlphabet[(v >> 18) & 63]);
        out.push_back(kAlphabet[(v >> 12) & 63]);
        out.push_back(i + 1 < bytes.size() ? kAlphabet[(v >> 6) & 63] : '=');
        out.push_back('=');
    }
    return out;
}

std::string serverInfoJson(const std::string& session_id) {
    return json{
        {"op", "serverInfo"},
        {"name", "handd-web"},
        {"capabilities", json::array()},
        {"supportedEncodings", json::array()},
        {"metadata", {{"extensions", "subscriptions may set maxRateHz and acked (docs/web.md)"}}},
        {"sessionId", session_id}}
        .dump();
}

std::string advertiseJson() {
    static const std::string text = [] {
        json channels = json::array();
        for (int i = 0; i < kChannelCount; ++i) {
            const ChannelInfo& c = channelTable()[i];
            channels.push_back({{"id", static_cast<std::uint32_t>(c.channel)},
                                {"topic", c.topic},
                                {"encoding", "protobuf"},
                                {"schemaName", c.type->full_name()},
                                {"schemaEncoding", "protobuf"},
                                {"schema", base64(fileDescriptorSet(*c.type))}});
        }
        return json{{"op", "advertise"}, {"channels", channels}}.dump();
    }();
    return text;
}

std::string statusJson(int level, std::string_view message) {
    return json{{"op", "status"}, {"level", level}, {"message", message}}.dump(
        -1, ' ', false, json::error_handler_t::replace);
}

std::string statusJson(int level, std::string_view message, std::string_view id) {
    return json{{"op", "status"}, {"level", level}, {"message", message}, {"id", id}}.dump(
        -1, ' ', false, json::error_handler_t::replace);
}

std::string removeStatusJson(std::string_view id) {
    return json{{"op", "removeStatus"}, {"statusIds", json::array({id})}}.dump(
        -1, ' ', false, json::error_handler_t::replace);
}

ClientOp parseClientOp(std::string_view text) {
    const json doc = json::parse(text, nullptr, false);
    if (doc.is_discarded() || !doc.is_object())
        return invalid("not a JSON object");
    const auto op = doc.find("op");
    if (op == doc.end() || !op->is_string())
        return invalid("no \"op\" string");
    const std::string& name = op->get_ref<const std::string&>();
    ClientOp out;
    if (name == "subscribe") {
        const auto subs = doc.find("subscriptions");
        if (subs == doc.end() || !subs->is_array())
            return invalid("subscribe: no \"subscriptions\" array");
        if (subs->size() > kMaxItemsPerOp)
            return invalid("subscribe: more than 64 subscriptions in one message");
        for (const json& s : *subs) {
            if (!s.is_object() || !s.contains("id") || !s.contains("channelId"))
                return invalid("subscribe: each subscription needs id and channelId");
            const auto id = wholeNumber(s["id"], 0xffffffffu);
            const auto channel = wholeNumber(s["channelId"], 0xffffffffu);
            if (!id || !channel)
                return invalid("subscribe: id and channelId are 32-bit unsigned numbers");
            SubscribeItem item{static_cast<std::uint32_t>(*id), *channel, 0.0};
            if (const auto rate = s.find("maxRateHz"); rate != s.end()) {
                if (!rate->is_number() || !(rate->get<double>() >= 0.0) ||
                    !std::isfinite(rate->get<double>()))
                    return invalid("subscribe: maxRateHz is a number >= 0");
                item.max_rate_hz = rate->get<double>();
            }
            if (const auto acked = s.find("acked"); acked != s.end()) {
                if (!acked->is_boolean())
                    return invalid("subscribe: acked is true or false");
                item.acked = acked->get<bool>();
            }
            out.subscribe.push_back(item);
        }
        out.kind = ClientOp::Kind::Subscribe;
        return out;
    }
    if (name == "unsubscribe") {
        const auto ids = doc.find("subscriptionIds");
        if (ids == doc.end() || !ids->is_array())
            return invalid("unsubscribe: no \"subscriptionIds\" array");
        if (ids->size() > kMaxItemsPerOp)
            return invalid("unsubscribe: more than 64 ids in one message");
        for (const json& v : *ids) {
            const auto id = wholeNumber(v, 0xffffffffu);
            if (!id)
                return invalid("unsubscribe: ids are 32-bit unsigned numbers");
            out.unsubscribe.push_back(static_cast<std::uint32_t>(*id));
        }
        out.kind = ClientOp::Kind::Unsubscribe;
        return out;
    }
    if (name == "ack") {
        const auto id = doc.find("subscriptionId");
        const auto value = id == doc.end() ? std::nullopt : wholeNumber(*id, 0xffffffffu);
        if (!value)
            return invalid("ack: subscriptionId is a 32-bit unsigned number");
        out.unsubscribe.push_back(static_cast<std::uint32_t>(*value));
        out.kind = ClientOp::Kind::Ack;
        return out;
    }
    out.kind = ClientOp::Kind::Unsupported;
    out.error = "op \"" + name.substr(0, 64) + "\" is not supported by handd-web";
    out.loggable = foxgloveOp(name) ? out.error
                                    : "an op unknown to foxglove.websocket.v1 (its name " +
                                          std::to_string(name.size()) + " bytes, not shown)";
    return out;
}

void messageDataHeader(std::uint8_t (&out)[kMessageDataHeader], std::uint32_t subscription,
                       std::uint64_t timestamp_ns) {
    out[0] = 0x01;
    for (int i = 0; i < 4; ++i)
        out[1 + i] = static_cast<std::uint8_t>(subscription >> (8 * i));
    for (int i = 0; i < 8; ++i)
        out[5 + i] = static_cast<std::uint8_t>(timestamp_ns >> (8 * i));
}

} // namespace handd::web
