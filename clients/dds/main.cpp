// handd-dds: publishes a handd daemon's streams on DDS in ROS 2's types and names.
#include <atomic>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <string>

#include <CLI/CLI.hpp>

#include "clients/dds/bridge/bridge.hpp"
#include "clients/dds/bridge/config.hpp"
#include "clients/flags/command_line.hpp"

namespace {

std::atomic<bool> g_stop{false};

void onSignal(int) {
    g_stop = true;
}

constexpr const char* kDefaultConfig = "/etc/handd/handd-dds.toml";

} // namespace

int main(int argc, char** argv) {
    CLI::App app{"handd-dds: handd's joint states, TF, markers, contacts and status on DDS, "
                 "as ROS 2 (rmw_cyclonedds) names and types them. Network settings: "
                 "CYCLONEDDS_URI (docs/dds.md)."};
    handd::client_flags::addVersionFlag(app, "handd-dds");
    std::string connect;
    std::string config_path;
    app.add_option("--connect", connect,
                   "the daemon's endpoint (unix:PATH, tcp://HOST:PORT); default: the config "
                   "file's, else the daemon's default Unix socket");
    app.add_option("--config", config_path,
                   std::string("settings file (default: ") + kDefaultConfig + " when it exists)");
    if (const auto exit = handd::client_flags::parseCommandLine(app, argc, argv, "handd-dds"))
        return *exit;

    handd::dds::BridgeConfig config;
    try {
        if (config_path.empty() && std::filesystem::exists(kDefaultConfig))
            config_path = kDefaultConfig;
        config =
            config_path.empty() ? handd::dds::defaultConfig() : handd::dds::loadConfig(config_path);
    } catch (const handd::dds::BridgeConfigError& e) {
        std::fprintf(stderr, "handd-dds: %s\n", e.what());
        return 2;
    }
    if (!connect.empty())
        config.connect = connect;
    // A daemon that is down is waited for; an endpoint that can never parse would be retried
    // as if it were, forever, so it is refused here, naming where it came from.
    if (const std::string problem = handd::client_flags::endpointProblem(config.connect);
        !problem.empty()) {
        const std::string origin = connect.empty() ? config_path + ": connect" : "--connect";
        std::fprintf(stderr, "handd-dds: %s: %s\n", origin.c_str(), problem.c_str());
        return handd::client_flags::kUsageExit;
    }

    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);
    try {
        const handd::dds::BridgeCounters counters = handd::dds::runBridge(config, g_stop);
        std::fprintf(stderr, "handd-dds: stopped after %llu frames, %llu reconnections\n",
                     static_cast<unsigned long long>(counters.frames),
                     static_cast<unsigned long long>(counters.reconnects));
    } catch (const std::exception& e) {
        std::fprintf(stderr, "handd-dds: %s\n", e.what());
        return 1;
    }
    return 0;
}
