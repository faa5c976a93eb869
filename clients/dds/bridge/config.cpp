// Reads handd-dds.toml: every key checked, unknown keys refused (a typo must not pass).
#include "clients/dds/bridge/config.hpp"

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <toml++/toml.h>

namespace handd::dds {

namespace {

constexpr double kMaxRateHz = 100000.0;
constexpr std::int64_t kMaxDepth = 100000;

[[noreturn]] void fail(const std::string& origin, const std::string& key, const std::string& why) {
    throw BridgeConfigError(origin + ": " + key + ": " + why);
}

void refuseUnknown(const toml::table& table, const std::set<std::string>& known,
                   const std::string& origin, const std::string& where) {
    for (const auto& [key, value] : table) {
        (void)value;
        if (!known.contains(std::string(key.str())))
            fail(origin, where + std::string(key.str()), "unknown key");
    }
}

std::string readString(const toml::table& table, const char* key, const std::string& fallback,
                       const std::string& origin, const std::string& where) {
    const toml::node* node = table.get(key);
    if (node == nullptr)
        return fallback;
    const auto value = node->value<std::string>();
    if (!value || !node->is_string())
        fail(origin, where + key, "must be a string");
    return *value;
}

// Letters, digits, '_' and '/': what a ROS name allows (without substitutions: handd-dds is no
// node, so '~' and '{}' mean nothing here), and a frame id that tf2 and RViz take.
void checkCharacters(const std::string& value, bool allow_empty, const std::string& origin,
                     const std::string& key) {
    if (value.empty() && !allow_empty)
        fail(origin, key, "must not be empty");
    for (const char c : value) {
        const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') ||
                        (c >= '0' && c <= '9') || c == '_' || c == '/';
        if (!ok)
            fail(origin, key, "'" + value + "': only letters, digits, '_' and '/'");
    }
    if (value.find("//") != std::string::npos)
        fail(origin, key, "'" + value + "': empty name component");
}

// ROS 2's rules for topic names and namespaces (rcl_validate_topic_name,
// rmw_validate_namespace; the design article "Topic and Service name mapping to DDS"): no
// trailing '/', no token that starts with a digit. `ros2 topic echo` cannot name a topic that
// breaks them. A namespace may be empty or "/" (the root).
void checkRosName(const std::string& value, bool is_namespace, const std::string& origin,
                  const std::string& key) {
    checkCharacters(value, is_namespace, origin, key);
    if (is_namespace && (value.empty() || value == "/"))
        return;
    if (value.ends_with('/'))
        fail(origin, key, "'" + value + "': must not end with '/' (ROS 2 name rules)");
    for (std::size_t i = 0; i < value.size(); ++i) {
        if ((i == 0 || value[i - 1] == '/') && value[i] >= '0' && value[i] <= '9')
            fail(origin, key,
                 "'" + value + "': a name token must not start with a digit (ROS 2 name rules)");
    }
}

// tf2 refuses frame ids that start with '/' (a ROS 1 habit): RViz with such a fixed frame
// shows nothing. Every frame id handd-dds gives is the world frame or begins with the prefix.
void checkFrameId(const std::string& value, bool allow_empty, const std::string& origin,
                  const std::string& key) {
    checkCharacters(value, allow_empty, origin, key);
    if (value.starts_with('/'))
        fail(origin, key, "'" + value + "': tf2 frame ids must not start with '/'");
}

void readTopic(const toml::table& table, TopicSetting& topic, bool carries_objects,
               const std::string& origin, const std::string& where) {
    std::set<std::string> known = {"name",        "rate_hz",    "enabled",
                                   "reliability", "durability", "depth"};
    if (carries_objects)
        known.insert("objects_refresh_hz");
    refuseUnknown(table, known, origin, where);
    topic.ros_name = readString(table, "name", topic.ros_name, origin, where);
    checkRosName(topic.ros_name, false, origin, where + "name");
    if (const toml::node* node = table.get("rate_hz")) {
        const auto rate = node->value<double>();
        if (!rate || !(*rate >= 0.0 && *rate <= kMaxRateHz))
            fail(origin, where + "rate_hz", "must be a number from 0 (every tick) to 100000");
        topic.rate_hz = *rate;
    }
    if (const toml::node* node = table.get("enabled")) {
        if (!node->is_boolean())
            fail(origin, where + "enabled", "must be true or false");
        topic.enabled = *node->value<bool>();
    }
    const std::string reliability = readString(table, "reliability", "", origin, where);
    if (reliability == "reliable")
        topic.qos.reliability = Reliability::Reliable;
    else if (reliability == "best_effort")
        topic.qos.reliability = Reliability::BestEffort;
    else if (!reliability.empty())
        fail(origin, where + "reliability", "'reliable' or 'best_effort'");
    const std::string durability = readString(table, "durability", "", origin, where);
    if (durability == "volatile")
        topic.qos.durability = Durability::Volatile;
    else if (durability == "transient_local")
        topic.qos.durability = Durability::TransientLocal;
    else if (!durability.empty())
        fail(origin, where + "durability", "'volatile' or 'transient_local'");
    if (const toml::node* node = table.get("depth")) {
        const auto depth = node->value<std::int64_t>();
        if (!node->is_integer() || !depth || *depth < 1 || *depth > kMaxDepth)
            fail(origin, where + "depth", "must be an integer from 1 to 100000");
        topic.qos.depth = static_cast<std::int32_t>(*depth);
    }
    if (const toml::node* node = table.get("objects_refresh_hz")) {
        const auto rate = node->value<double>();
        if (!rate || !(*rate >= 0.0 && *rate <= kMaxRateHz))
            fail(origin, where + "objects_refresh_hz",
                 "must be a number from 0 (every object in every sample) to 100000");
        topic.objects_refresh_hz = *rate;
    }
}

} // namespace

BridgeConfig defaultConfig() {
    BridgeConfig config;
    for (const TopicSpec& spec : topicTable()) {
        TopicSetting& topic = config.topics[static_cast<std::size_t>(spec.id)];
        topic.ros_name = std::string(spec.ros_name);
        topic.qos = spec.qos;
        topic.rate_hz = spec.rate_hz;
    }
    return config;
}

BridgeConfig parseConfig(const std::string& text, const std::string& origin) {
    toml::table root;
    try {
        root = toml::parse(text, origin);
    } catch (const toml::parse_error& e) {
        std::ostringstream what;
        what << origin << ":" << e.source().begin.line << ": " << e.description();
        throw BridgeConfigError(what.str());
    }
    BridgeConfig config = defaultConfig();
    refuseUnknown(root,
                  {"connect", "domain_id", "namespace", "world_frame", "frame_prefix",
                   "reconnect_max_ms", "topics"},
                  origin, "");
    config.connect = readString(root, "connect", config.connect, origin, "");
    if (const toml::node* node = root.get("domain_id")) {
        const auto id = node->value<std::int64_t>();
        // DDSI-RTPS's port mapping leaves domain ids 0..232 on the default ports.
        if (!node->is_integer() || !id || *id < 0 || *id > 232)
            fail(origin, "domain_id", "must be an integer from 0 to 232");
        config.domain_id = static_cast<std::uint32_t>(*id);
    }
    config.ns = readString(root, "namespace", config.ns, origin, "");
    checkRosName(config.ns, true, origin, "namespace");
    config.world_frame = readString(root, "world_frame", config.world_frame, origin, "");
    checkFrameId(config.world_frame, false, origin, "world_frame");
    config.frame_prefix = readString(root, "frame_prefix", config.frame_prefix, origin, "");
    checkFrameId(config.frame_prefix, true, origin, "frame_prefix");
    if (const toml::node* node = root.get("reconnect_max_ms")) {
        const auto ms = node->value<std::int64_t>();
        if (!node->is_integer() || !ms || *ms < 10 || *ms > 60000)
            fail(origin, "reconnect_max_ms", "must be an integer from 10 to 60000");
        config.reconnect_max_ms = static_cast<std::uint32_t>(*ms);
    }
    if (const toml::node* node = root.get("topics")) {
        const toml::table* topics = node->as_table();
        if (topics == nullptr)
            fail(origin, "topics", "must be a table");
        std::set<std::string> keys;
        for (const TopicSpec& spec : topicTable())
            keys.insert(std::string(spec.key));
        refuseUnknown(*topics, keys, origin, "topics.");
        for (const TopicSpec& spec : topicTable()) {
            const toml::node* entry = topics->get(spec.key);
            if (entry == nullptr)
                continue;
            const std::string where = "topics." + std::string(spec.key) + ".";
            if (!entry->is_table())
                fail(origin, where, "must be a table");
            readTopic(*entry->as_table(), config.topics[static_cast<std::size_t>(spec.id)],
                      spec.id == TopicId::Tf || spec.id == TopicId::Markers, origin, where);
        }
    }
    // rmw's limit on a fully qualified topic name (RMW_TOPIC_MAX_NAME_LENGTH, 255 less room
    // for its prefixes): longer ones no ROS 2 node can create.
    constexpr std::size_t kMaxFullName = 255 - 8;
    for (const TopicSpec& spec : topicTable()) {
        const std::string full = ddsTopicName(config.ns, config.topic(spec.id).ros_name).substr(2);
        if (full.size() > kMaxFullName)
            fail(origin, "topics." + std::string(spec.key) + ".name",
                 "'" + full + "': longer than 247 characters with the namespace (ROS 2's limit)");
    }
    // Status is no stream of ticks: its rate is the heartbeat's, which a watchdog counts on
    // (it is also published on each change). "Every tick" has no meaning for it, and 0 as
    // "never" would silence the heartbeat: refused.
    if (config.topic(TopicId::Status).rate_hz == 0.0)
        fail(origin, "topics.status.rate_hz",
             "must be above 0: the heartbeat's rate (status is also published on each change)");
    return config;
}

namespace {

// What a path is, for the refusal of one that is no regular file (handd's words).
std::string fileKind(std::filesystem::file_type type) {
    switch (type) {
    case std::filesystem::file_type::directory:
        return "a directory";
    case std::filesystem::file_type::fifo:
        return "a FIFO";
    case std::filesystem::file_type::character:
        return "a character device";
    case std::filesystem::file_type::block:
        return "a block device";
    case std::filesystem::file_type::socket:
        return "a socket";
    default:
        return "not a file";
    }
}

} // namespace

BridgeConfig loadConfig(const std::string& path) {
    // A directory opens as an empty stream and would parse as an empty file: the defaults, on
    // domain 0, where the operator meant their file (a FIFO would block the start).
    std::error_code error;
    const std::filesystem::file_status status = std::filesystem::status(path, error);
    if (!error && std::filesystem::exists(status) && !std::filesystem::is_regular_file(status))
        throw BridgeConfigError(path + ": not a regular file (" + fileKind(status.type()) + ")");
    std::ifstream in(path);
    if (!in)
        throw BridgeConfigError(path + ": cannot be read");
    std::ostringstream text;
    text << in.rdbuf();
    // A settings file is a few hundred bytes; a huge one is a mistake, not a config.
    if (text.str().size() > 1024 * 1024)
        throw BridgeConfigError(path + ": larger than 1 MiB");
    return parseConfig(text.str(), path);
}

} // namespace handd::dds
