// handd-dds's names, types and QoS as ROS 2 (rmw_cyclonedds) maps them, seen by discovery,
// against the table below and the one in docs/dds.md; its settings file.
#include <fstream>
#include <sstream>
#include <thread>

#include <dds/dds.h>
#include <gtest/gtest.h>

#include "clients/dds/bridge/config.hpp"
#include "clients/dds/bridge/topics.hpp"
#include "tests/dds/dds_loopback.hpp"

namespace handd::testing {
namespace {

struct Expected {
    const char* topic;
    const char* ros_type;
    const char* dds_type;
    dds_reliability_kind_t reliability;
    dds_durability_kind_t durability;
    std::int32_t depth;
    const char* qos_text; // as docs/dds.md writes it
};

// ROS 2's conventions written out by hand: "rt/" + the fully qualified name,
// "<pkg>::msg::dds_::<Type>_".
const Expected kExpected[] = {
    {"rt/handd/joint_states", "sensor_msgs/msg/JointState", "sensor_msgs::msg::dds_::JointState_",
     DDS_RELIABILITY_BEST_EFFORT, DDS_DURABILITY_VOLATILE, 5, "best effort, volatile, keep last 5"},
    {"rt/handd/joint_states_measured", "sensor_msgs/msg/JointState",
     "sensor_msgs::msg::dds_::JointState_", DDS_RELIABILITY_BEST_EFFORT, DDS_DURABILITY_VOLATILE, 5,
     "best effort, volatile, keep last 5"},
    {"rt/tf", "tf2_msgs/msg/TFMessage", "tf2_msgs::msg::dds_::TFMessage_", DDS_RELIABILITY_RELIABLE,
     DDS_DURABILITY_VOLATILE, 100, "reliable, volatile, keep last 100"},
    {"rt/handd/markers", "visualization_msgs/msg/MarkerArray",
     "visualization_msgs::msg::dds_::MarkerArray_", DDS_RELIABILITY_BEST_EFFORT,
     DDS_DURABILITY_VOLATILE, 5, "best effort, volatile, keep last 5"},
    {"rt/handd/contacts", "handd_msgs/msg/ContactStates", "handd_msgs::msg::dds_::ContactStates_",
     DDS_RELIABILITY_RELIABLE, DDS_DURABILITY_VOLATILE, 10, "reliable, volatile, keep last 10"},
    {"rt/handd/grasp_events", "handd_msgs/msg/GraspEvent", "handd_msgs::msg::dds_::GraspEvent_",
     DDS_RELIABILITY_RELIABLE, DDS_DURABILITY_VOLATILE, 100, "reliable, volatile, keep last 100"},
    {"rt/handd/status", "handd_msgs/msg/Status", "handd_msgs::msg::dds_::Status_",
     DDS_RELIABILITY_RELIABLE, DDS_DURABILITY_TRANSIENT_LOCAL, 1,
     "reliable, transient local, keep last 1"},
    {"rt/handd/scene", "handd_msgs/msg/Scene", "handd_msgs::msg::dds_::Scene_",
     DDS_RELIABILITY_RELIABLE, DDS_DURABILITY_TRANSIENT_LOCAL, 1,
     "reliable, transient local, keep last 1"},
};

struct Discovered {
    std::string type;
    dds_reliability_kind_t reliability{};
    dds_durability_kind_t durability{};
    dds_history_kind_t history{};
    std::int32_t depth = 0;
    std::vector<dds_data_representation_id_t> representations;
};

// The publications of other participants on `domain`, by topic, once `count` are known.
std::map<std::string, Discovered> discoverPublications(std::uint32_t domain, std::size_t count) {
    const dds_entity_t participant = dds_create_participant(domain, nullptr, nullptr);
    EXPECT_GT(participant, 0);
    const dds_entity_t reader =
        dds_create_reader(participant, DDS_BUILTIN_TOPIC_DCPSPUBLICATION, nullptr, nullptr);
    std::map<std::string, Discovered> found;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    while (found.size() < count && std::chrono::steady_clock::now() < deadline) {
        void* samples[16] = {};
        dds_sample_info_t infos[16];
        const dds_return_t n = dds_take(reader, samples, infos, 16, 16);
        for (int i = 0; i < n; ++i) {
            if (!infos[i].valid_data)
                continue;
            const auto* e = static_cast<const dds_builtintopic_endpoint_t*>(samples[i]);
            Discovered d;
            d.type = e->type_name;
            dds_duration_t blocking = 0;
            dds_qget_reliability(e->qos, &d.reliability, &blocking);
            dds_qget_durability(e->qos, &d.durability);
            dds_qget_history(e->qos, &d.history, &d.depth);
            uint32_t reps = 0;
            dds_data_representation_id_t* values = nullptr;
            if (dds_qget_data_representation(e->qos, &reps, &values)) {
                d.representations.assign(values, values + reps);
                dds_free(values);
            }
            found[e->topic_name] = d;
        }
        if (n > 0)
            dds_return_loan(reader, samples, n);
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    dds_delete(participant);
    return found;
}

TEST(DdsNames, TopicsTypesAndQosAreRos2sSeenByDiscovery) {
    LoopbackDds dds;
    BridgeProcess bridge(dds.dir(), "domain_id = " + std::to_string(dds.domain()) +
                                        "\nconnect = \"unix:" + dds.dir() + "/none.sock\"\n");
    const auto found = discoverPublications(dds.domain(), std::size(kExpected));
    ASSERT_EQ(found.size(), std::size(kExpected)) << bridge.log();
    for (const Expected& e : kExpected) {
        SCOPED_TRACE(e.topic);
        const auto it = found.find(e.topic);
        ASSERT_NE(it, found.end());
        EXPECT_EQ(it->second.type, e.dds_type);
        EXPECT_EQ(it->second.reliability, e.reliability);
        EXPECT_EQ(it->second.durability, e.durability);
        EXPECT_EQ(it->second.history, DDS_HISTORY_KEEP_LAST);
        EXPECT_EQ(it->second.depth, e.depth);
        // rmw_cyclonedds speaks XCDR1 only.
        EXPECT_EQ(it->second.representations,
                  std::vector<dds_data_representation_id_t>{DDS_DATA_REPRESENTATION_XCDR1});
    }
    EXPECT_TRUE(bridge.running()) << "the daemon's absence is no reason to exit";
}

// docs/dds.md shows the same table: each topic's row names its types and its QoS.
TEST(DdsNames, DocsTableIsTheTopicTable) {
    std::ifstream in(std::string(HANDD_SOURCE_DIR) + "/docs/dds.md");
    std::stringstream text;
    text << in.rdbuf();
    const std::string doc = text.str();
    const auto begin = doc.find("<!-- topic table -->");
    const auto end = doc.find("<!-- end of topic table -->");
    ASSERT_NE(begin, std::string::npos);
    ASSERT_NE(end, std::string::npos);
    std::istringstream rows(doc.substr(begin, end - begin));
    std::map<std::string, std::string> by_topic;
    for (std::string row; std::getline(rows, row);) {
        const auto open = row.find("| `rt/");
        if (open != 0)
            continue;
        const auto close = row.find('`', 3);
        by_topic[row.substr(3, close - 3)] = row;
    }
    EXPECT_EQ(by_topic.size(), std::size(kExpected));
    for (const Expected& e : kExpected) {
        SCOPED_TRACE(e.topic);
        ASSERT_TRUE(by_topic.contains(e.topic));
        const std::string& row = by_topic[e.topic];
        EXPECT_NE(row.find(std::string("`") + e.ros_type + "`"), std::string::npos) << row;
        EXPECT_NE(row.find(std::string("`") + e.dds_type + "`"), std::string::npos) << row;
        EXPECT_NE(row.find(e.qos_text), std::string::npos) << row;
    }
}

TEST(DdsNames, RosNamesMapAsRmwCycloneddsDoes) {
    EXPECT_EQ(dds::ddsTopicName("handd", "joint_states"), "rt/handd/joint_states");
    EXPECT_EQ(dds::ddsTopicName("/lab/left/", "markers"), "rt/lab/left/markers");
    EXPECT_EQ(dds::ddsTopicName("handd", "/tf"), "rt/tf");
    EXPECT_EQ(dds::ddsTopicName("", "status"), "rt/status");
}

TEST(DdsConfig, FileSettingsAndRefusals) {
    const dds::BridgeConfig c = dds::parseConfig(R"(
domain_id = 7
namespace = "glove_station_2"
world_frame = "lab"
frame_prefix = "s2_"
[topics.joint_states]
rate_hz = 0
[topics.markers]
rate_hz = 60
reliability = "reliable"
[topics.scene]
enabled = false
)",
                                                 "t.toml");
    EXPECT_EQ(c.domain_id, 7U);
    EXPECT_EQ(c.ns, "glove_station_2");
    EXPECT_EQ(c.world_frame, "lab");
    EXPECT_EQ(c.topic(dds::TopicId::JointStates).rate_hz, 0.0);
    EXPECT_EQ(c.topic(dds::TopicId::JointStatesMeasured).rate_hz, 100.0);
    EXPECT_EQ(c.topic(dds::TopicId::Markers).rate_hz, 60.0);
    EXPECT_EQ(c.topic(dds::TopicId::Markers).qos.reliability, dds::Reliability::Reliable);
    EXPECT_FALSE(c.topic(dds::TopicId::Scene).enabled);
    EXPECT_EQ(c.topic(dds::TopicId::Tf).ros_name, "/tf");
    const auto refused = [](const std::string& text, const std::string& says) {
        try {
            dds::parseConfig(text, "bad.toml");
            ADD_FAILURE() << "accepted: " << text;
        } catch (const dds::BridgeConfigError& e) {
            EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
        }
    };
    refused("domain = 3", "bad.toml: domain: unknown key");
    refused("domain_id = 233", "domain_id: must be an integer from 0 to 232");
    refused("namespace = \"a b\"", "namespace: 'a b': only letters");
    refused("[topics.joint_state]\nrate_hz = 1", "topics.joint_state: unknown key");
    refused("[topics.tf]\nrate_hz = -1", "topics.tf.rate_hz");
    refused("[topics.tf]\nreliability = \"sometimes\"", "topics.tf.reliability");
    refused("[topics.status]\ndepth = 0", "topics.status.depth");
    refused("namespace = ", "bad.toml:1:");
}

// handd_msgs is shipped twice: the .msg files of the ROS 2 package and the IDL handd-dds is
// built from. Each IDL member is its .msg field, in order, named with ROS 2's trailing
// underscore, of the IDL type rosidl gives the .msg type.
TEST(DdsNames, HanddMsgsIdlIsItsMsgFiles) {
    const std::map<std::string, std::string> idl_type = {
        {"int32", "int32"},   {"uint32", "uint32"},  {"uint8", "uint8"},  {"int64", "int64"},
        {"uint64", "uint64"}, {"float64", "double"}, {"bool", "boolean"}, {"string", "string"}};
    const auto idlOf = [&](std::string type) {
        const bool sequence = type.ends_with("[]");
        if (sequence)
            type.resize(type.size() - 2);
        std::string out;
        if (idl_type.contains(type)) {
            out = idl_type.at(type);
        } else {
            const auto slash = type.find('/');
            const std::string pkg =
                slash == std::string::npos ? "handd_msgs" : type.substr(0, slash);
            out = pkg + "::msg::dds_::" + type.substr(slash + 1) + "_";
        }
        return sequence ? "sequence<" + out + ">" : out;
    };
    const std::string root = std::string(HANDD_SOURCE_DIR) + "/clients/dds/";
    std::size_t messages = 0;
    for (const auto& entry : std::filesystem::directory_iterator(root + "ros/handd_msgs/msg")) {
        const std::string name = entry.path().stem().string();
        SCOPED_TRACE(name);
        std::vector<std::string> from_msg, from_idl;
        std::ifstream msg(entry.path());
        for (std::string line; std::getline(msg, line);) {
            std::istringstream words(line.substr(0, line.find('#')));
            std::string type, field;
            if (words >> type >> field && field.find('=') == std::string::npos)
                from_msg.push_back(idlOf(type) + " " + field + "_;");
        }
        std::ifstream idl(root + "idl/handd_msgs/msg/" + name + ".idl");
        bool in_struct = false;
        for (std::string line; std::getline(idl, line);) {
            if (line.starts_with("struct " + name + "_ {")) {
                in_struct = true;
            } else if (in_struct && line.starts_with("};")) {
                break;
            } else if (in_struct) {
                from_idl.push_back(line.substr(line.find_first_not_of(' ')));
            }
        }
        EXPECT_FALSE(from_msg.empty());
        EXPECT_EQ(from_idl, from_msg);
        ++messages;
    }
    EXPECT_EQ(messages, 9U);
}

// The shipped settings file is the table's defaults, spelt out, and the unit is hardened as
// handd.service is (systemd-analyze's own checks: tests/service).
TEST(DdsService, ShippedConfigAndUnit) {
    const std::string dir = std::string(HANDD_SOURCE_DIR) + "/systemd/";
    const dds::BridgeConfig shipped = dds::loadConfig(dir + "handd-dds.toml");
    const dds::BridgeConfig defaults = dds::defaultConfig();
    EXPECT_EQ(shipped.connect, "unix:/run/handd/handd.sock");
    EXPECT_EQ(shipped.ns, defaults.ns);
    EXPECT_EQ(shipped.domain_id, defaults.domain_id);
    EXPECT_EQ(shipped.frame_prefix, defaults.frame_prefix);
    for (const dds::TopicSpec& spec : dds::topicTable()) {
        EXPECT_EQ(shipped.topic(spec.id).rate_hz, defaults.topic(spec.id).rate_hz) << spec.key;
        EXPECT_EQ(shipped.topic(spec.id).ros_name, defaults.topic(spec.id).ros_name);
    }
    std::ifstream in(dir + "handd-dds.service");
    std::map<std::string, std::vector<std::string>> unit;
    for (std::string line; std::getline(in, line);) {
        const auto eq = line.find('=');
        if (eq != std::string::npos && line[0] != '#')
            unit[line.substr(0, eq)].push_back(line.substr(eq + 1));
    }
    using V = std::vector<std::string>;
    EXPECT_EQ(unit["ExecStart"], V{"/usr/bin/handd-dds --config /etc/handd/handd-dds.toml"});
    EXPECT_EQ(unit["Restart"], V{"on-failure"});
    EXPECT_NE(unit["After"].at(0).find("handd.service"), std::string::npos);
    EXPECT_NE(unit["Wants"].at(0).find("handd.service"), std::string::npos);
    EXPECT_EQ(unit["User"], V{"handd"});
    EXPECT_EQ(unit["NoNewPrivileges"], V{"yes"});
    EXPECT_EQ(unit["ProtectSystem"], V{"strict"});
    EXPECT_EQ(unit["CapabilityBoundingSet"], V{""});
}

} // namespace
} // namespace handd::testing
