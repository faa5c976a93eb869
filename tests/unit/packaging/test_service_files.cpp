// The service's files and decisions: the example config through the real option parser, its
// comments, its agreement with the units; the watchdog gate; what a reload applies or defers.
// links: handd_app handd_config handd_proto
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "config/config_error.hpp"
#include "config/parameters.hpp"
#include "daemon/app/options.hpp"
#include "daemon/app/reload.hpp"
#include "daemon/app/service_notify.hpp"

using namespace handd;

namespace {

const std::string kConfig = std::string(HANDD_SOURCE_DIR) + "/systemd/handd.toml";

std::string slurp(const std::string& path) {
    std::ifstream in(path);
    return std::string(std::istreambuf_iterator<char>(in), {});
}

std::vector<std::string> lines(const std::string& path) {
    std::istringstream in(slurp(path));
    std::vector<std::string> out;
    for (std::string line; std::getline(in, line);)
        out.push_back(line);
    return out;
}

// The values of `Key=` lines of a unit file.
std::vector<std::string> unitValues(const std::string& unit, const std::string& key) {
    std::vector<std::string> out;
    for (const auto& line : lines(std::string(HANDD_SOURCE_DIR) + "/systemd/" + unit))
        if (line.rfind(key + "=", 0) == 0)
            out.push_back(line.substr(key.size() + 1));
    return out;
}

} // namespace

TEST(ExampleConfig, LoadsThroughTheOptionParserWithTheDefaults) {
    const char* argv[] = {"handd", "--config", kConfig.c_str()};
    app::ParseOutcome outcome = app::parseOptions(3, argv, "test");
    ASSERT_TRUE(outcome.options) << outcome.output;
    const app::Options& o = *outcome.options;
    const app::Options defaults;
    EXPECT_EQ(o.listen,
              (std::vector<std::string>{"tcp://127.0.0.1:7464", "unix:/run/handd/handd.sock"}));
    EXPECT_EQ(o.rate_hz, defaults.rate_hz);
    EXPECT_EQ(o.realtime_priority, defaults.realtime_priority);
    EXPECT_EQ(o.glove, "sim");
    EXPECT_EQ(o.tracker, "sim");
    EXPECT_TRUE(o.scene.empty());
    EXPECT_TRUE(o.auth_token_file.empty());
    EXPECT_EQ(o.server.max_clients, defaults.server.max_clients);
    EXPECT_EQ(o.server.write_timeout, defaults.server.write_timeout);
    EXPECT_EQ(o.server.every_frame_queue, defaults.server.every_frame_queue);
    EXPECT_EQ(o.server.io_uring, defaults.server.io_uring);
    EXPECT_EQ(o.server.io_realtime_priority, defaults.server.io_realtime_priority);
    EXPECT_EQ(o.log_level, log::Level::Info);
    EXPECT_EQ(o.log_target, log::Target::Auto);
    for (const config::ParameterSpec& spec : config::parameters())
        EXPECT_EQ(config::valueText(spec, o.params), config::valueText(spec, model::Params{}))
            << spec.name;
}

// Every key, set or shown commented out, has a comment of its own above it, and every key
// the parser knows is there.
TEST(ExampleConfig, CommentsEveryKeyAndShowsThemAll) {
    const std::regex key_line(R"(^(# )?([a-z_]+) = )");
    std::set<std::string> keys;
    std::string previous;
    for (const auto& line : lines(kConfig)) {
        std::smatch m;
        if (std::regex_search(line, m, key_line)) {
            keys.insert(m[2]);
            const bool commented_out = m[1].matched;
            // A set key needs a comment line above it; a commented-out one is its own
            // example and needs an explaining line above it as well.
            EXPECT_TRUE(!previous.empty() && previous[0] == '#' &&
                        !std::regex_search(previous, key_line))
                << "no comment above: " << line << (commented_out ? " (commented out)" : "");
        }
        if (!line.empty())
            previous = line;
    }
    for (const char* key :
         {"listen", "rate", "realtime_priority", "glove", "tracker", "mode", "scene", "hand",
          "calibration", "record_input", "log_level", "log_target", "auth_token_file",
          "write_timeout_ms", "every_frame_queue", "max_clients", "io_threads", "io_uring"})
        EXPECT_TRUE(keys.count(key)) << key;
    for (const config::ParameterSpec& spec : config::parameters())
        EXPECT_TRUE(keys.count(std::string(config::keyOf(spec)))) << spec.name;
}

// The config's endpoints are the socket unit's, and the unit allows more descriptors than
// the config allows clients.
TEST(ExampleConfig, AgreesWithTheUnits) {
    EXPECT_EQ(unitValues("handd.socket", "ListenStream"),
              (std::vector<std::string>{"/run/handd/handd.sock", "127.0.0.1:7464"}));
    app::Options o;
    app::applyConfigFile(kConfig, o);
    const auto nofile = unitValues("handd.service", "LimitNOFILE");
    ASSERT_EQ(nofile.size(), 1u);
    EXPECT_GT(std::stoul(nofile[0]), 2 * o.server.max_clients + 64);
    EXPECT_EQ(unitValues("handd.service", "ExecStart"),
              std::vector<std::string>{"/usr/bin/handd --config /etc/handd/handd.toml"});
    EXPECT_EQ(unitValues("handd.service", "Type"), std::vector<std::string>{"notify"});
    EXPECT_EQ(unitValues("handd.service", "User"), std::vector<std::string>{"handd"});
}

// handd-web's unit: hardened as handd's is (every sandboxing line of handd.service that does not
// concern devices or real time is in it), on handd's socket, with no capability.
TEST(WebUnit, IsHardenedLikeTheDaemonsAndUsesItsSocket) {
    for (const char* key : {"NoNewPrivileges",
                            "ProtectSystem",
                            "ProtectHome",
                            "PrivateTmp",
                            "PrivateMounts",
                            "ProtectKernelTunables",
                            "ProtectKernelModules",
                            "ProtectKernelLogs",
                            "ProtectControlGroups",
                            "ProtectClock",
                            "ProtectHostname",
                            "ProtectProc",
                            "ProcSubset",
                            "PrivateIPC",
                            "RemoveIPC",
                            "KeyringMode",
                            "RestrictNamespaces",
                            "RestrictSUIDSGID",
                            "LockPersonality",
                            "MemoryDenyWriteExecute",
                            "IPAddressDeny",
                            "IPAddressAllow",
                            "SystemCallArchitectures",
                            "SystemCallErrorNumber"})
        EXPECT_EQ(unitValues("handd-web.service", key), unitValues("handd.service", key)) << key;
    EXPECT_EQ(unitValues("handd-web.service", "SystemCallFilter")[0], "@system-service");
    EXPECT_EQ(unitValues("handd-web.service", "SystemCallFilter")[1],
              unitValues("handd.service", "SystemCallFilter")[1]);
    EXPECT_EQ(unitValues("handd-web.service", "CapabilityBoundingSet"),
              std::vector<std::string>{""});
    EXPECT_EQ(unitValues("handd-web.service", "DynamicUser"), std::vector<std::string>{"yes"});
    EXPECT_EQ(unitValues("handd-web.service", "SupplementaryGroups"),
              unitValues("handd.socket", "SocketGroup"));
    EXPECT_EQ(unitValues("handd-web.service", "ExecStart"),
              std::vector<std::string>{"/usr/bin/handd-web --connect unix:" +
                                       unitValues("handd.socket", "ListenStream")[0] +
                                       " --listen 127.0.0.1:8765"});
    EXPECT_GE(std::stoul(unitValues("handd-web.service", "LimitNOFILE").at(0)), 2048u);
}

TEST(WatchdogGate, PingsOnlyForALoopThatMoved) {
    app::WatchdogGate gate(100);
    EXPECT_TRUE(gate.due(5, 0));    // the first check pings
    EXPECT_FALSE(gate.due(9, 50));  // not due yet, whatever the heartbeat
    EXPECT_TRUE(gate.due(9, 100));  // due and moved
    EXPECT_FALSE(gate.due(9, 200)); // due, but the loop stood still: no ping
    EXPECT_TRUE(gate.stalled());
    EXPECT_FALSE(gate.due(9, 300)); // still stuck: still none, systemd will act
    EXPECT_TRUE(gate.due(10, 400)); // moving again
    EXPECT_FALSE(gate.stalled());
}

TEST(DeviceStates, StatusTextFollowsTheEvents) {
    app::DeviceStates states;
    EXPECT_EQ(states.text("sim:demo", "sim:demo"),
              "glove sim:demo waiting, tracker sim:demo waiting");
    v1::DeviceEvent lost;
    lost.set_role(v1::DEVICE_ROLE_TRACKER);
    lost.set_connected(false);
    states.update(lost);
    EXPECT_TRUE(states.changed());
    EXPECT_EQ(states.text("g", "t"), "glove g waiting, tracker t LOST");
    EXPECT_FALSE(states.changed());
    v1::DeviceEvent found;
    found.set_role(v1::DEVICE_ROLE_GLOVE);
    found.set_connected(true);
    states.update(found);
    EXPECT_EQ(states.text("g", "t"), "glove g connected, tracker t LOST");
}

TEST(Reload, ParametersBecomeControlsAndStartOnlyKeysWait) {
    app::Options running;
    app::Options fresh = running;
    fresh.params.kr = 0.25;
    fresh.params.weighting = model::MomentWeighting::Paper;
    fresh.rate_hz = 500.0;
    fresh.server.max_clients = 10;
    fresh.log_level = log::Level::Debug;
    const app::ReloadPlan plan = app::planReload(running, fresh);
    ASSERT_EQ(plan.controls.size(), 2u);
    EXPECT_EQ(plan.controls[0].set_parameter().parameter(), v1::PARAMETER_KR);
    EXPECT_DOUBLE_EQ(plan.controls[0].set_parameter().number(), 0.25);
    EXPECT_EQ(plan.controls[1].set_parameter().parameter(), v1::PARAMETER_WEIGHTING);
    EXPECT_EQ(plan.restart_only,
              (std::vector<std::string>{"rate 1000 -> 500", "server.max_clients 256 -> 10"}));
    EXPECT_EQ(plan.applied,
              (std::vector<std::string>{"kr 1 -> 0.25", "weighting inverse-square -> paper",
                                        "log_level info -> debug"}));
    const app::Options after = app::afterReload(running, fresh);
    EXPECT_EQ(after.params.kr, 0.25);
    EXPECT_EQ(after.rate_hz, 1000.0); // what still runs
    EXPECT_EQ(after.server.max_clients, 256u);
    EXPECT_EQ(after.log_level, log::Level::Debug);
}

// The [tracker] filter's keys are parameters: a reload applies them as controls, as it does
// [model]'s, and they are no change of the placement (which would wait for a restart).
TEST(Reload, TheTrackerFilterKeysBecomeControls) {
    app::Options running;
    app::applyConfigText("[tracker]\nhemisphere = \"lower\"\n", "a.toml", running);
    app::Options fresh;
    app::applyConfigText("[tracker]\nhemisphere = \"lower\"\nfilter = \"one-euro\"\n"
                         "beta = 12.5\n",
                         "a.toml", fresh);
    const app::ReloadPlan plan = app::planReload(running, fresh);
    EXPECT_TRUE(plan.restart_only.empty()) << plan.restart_only.front();
    ASSERT_EQ(plan.controls.size(), 2u);
    EXPECT_EQ(plan.controls[0].set_parameter().parameter(), v1::PARAMETER_TRACKER_FILTER);
    EXPECT_EQ(plan.controls[0].set_parameter().tracker_filter(), v1::TRACKER_FILTER_ONE_EURO);
    EXPECT_EQ(plan.controls[1].set_parameter().parameter(), v1::PARAMETER_TRACKER_BETA);
    EXPECT_EQ(plan.controls[1].set_parameter().number(), 12.5);
    EXPECT_EQ(plan.applied, (std::vector<std::string>{"tracker.filter off -> one-euro",
                                                      "tracker.beta 20 -> 12.5"}));
    EXPECT_EQ(app::afterReload(running, fresh).params.tracker_beta, 12.5);
}

TEST(Reload, TheSceneFileIsReadAgainAndABadOneRefusesTheWhole) {
    const std::string path = ::testing::TempDir() + "reload_scene.toml";
    std::ofstream(path) << "[[object]]\nid = 4\nshape = \"sphere\"\nradius = 0.03\n"
                           "position = [0, 0.1, 0]\n";
    app::Options running;
    app::Options fresh = running;
    fresh.scene = path;
    fresh.params.mu_max = 0.9;
    app::ReloadPlan plan = app::planReload(running, fresh);
    ASSERT_EQ(plan.controls.size(), 2u); // mu_max, then the scene with it as the default
    EXPECT_EQ(plan.controls[1].load_scene().objects_size(), 1);
    EXPECT_DOUBLE_EQ(plan.controls[1].load_scene().objects(0).mu_max(), 0.9);
    std::ofstream(path) << "[[object]]\nid = 4\nshape = \"sphere\"\nradius = 0\n"
                           "position = [0, 0.1, 0]\n";
    try {
        app::planReload(running, fresh);
        FAIL() << "a bad scene was accepted";
    } catch (const config::ConfigError& e) {
        EXPECT_NE(std::string(e.what()).find(path + ": object[0].radius"), std::string::npos)
            << e.what();
    }
}
