// Reads handd-dds.toml: every key checked, unknown keys refused (a typo must not pass).
#include "clients/dds/bridge/config.hpp"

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

// A ROS name or frame id of the characters ROS allows (letters, digits, '_', '/').
void checkName(const std::string& value, bool allow_empty, const std::string& origin,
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

void readTopic(const toml::table& table, TopicSetting& topic, const std::string& origin,
               const std::string& where) {
    refuseUnknown(table, {"name", "rate_hz", "enabled", "reliability", "durability", "depth"},
                  origin, where);
    topic.ros_name = readString(table, "name", topic.ros_name, origin, where);
    checkName(topic.ros_name, false, origin, where + "name");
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
    checkName(config.ns, true, origin, "namespace");
    config.world_frame = readString(root, "world_frame", config.world_frame, origin, "");
    checkName(config.world_frame, false, origin, "world_frame");
    config.frame_prefix = readString(root, "frame_prefix", config.frame_prefix, origin, "");
    checkName(config.frame_prefix, true, origin, "frame_prefix");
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
            readTopic(*entry->as_table(), config.topics[static_cast<std::size_t>(spec.id)], origin,
                      where);
        }
    }
    return config;
}

BridgeConfig loadConfig(const std::string& path) {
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
