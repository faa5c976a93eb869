// handd reloading its configuration on SIGHUP, through the real binary: good files applied,
// what needs a restart reported, bad files logged with nothing of them applied.
#include <csignal>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/integration/daemon_process.hpp"
#include "tests/integration/service_helpers.hpp"

using handd::testing::DaemonProcess;
using handd::testing::eventually;
using handd::testing::handctl;
using handd::testing::sceneSize;
using handd::testing::tempDir;

namespace {

constexpr const char* kThreeObjects = R"([[object]]
id = 1
shape = "sphere"
radius = 0.04
position = [0.0, 0.12, 0.05]

[[object]]
id = 2
shape = "box"
half_extents = [0.02, 0.03, 0.04]
position = [0.3, 0.0, 0.0]

[[object]]
id = 3
shape = "cylinder"
radius = 0.02
half_height = 0.05
position = [-0.3, 0.0, 0.0]
)";

class ReloadTest : public ::testing::Test {
protected:
    void SetUp() override {
        config_dir_ = tempDir();
        config_ = config_dir_ + "/handd.toml";
        writeConfig("kr = 0.5", "max_clients = 100");
        daemon_ = std::make_unique<DaemonProcess>(std::vector<std::string>{"--config", config_});
    }
    void writeConfig(const std::string& model, const std::string& server) {
        std::ofstream(config_) << "# written by test_service\n[model]\n"
                               << model << "\n\n[server]\n"
                               << server << "\n";
    }
    std::string status() { return handctl(daemon_->unix(), "status"); }
    // Waits for the n-th "reload" outcome line in the log (done or failed).
    bool reloadOutcomes(std::size_t n) {
        return eventually([&] {
            const std::string log = daemon_->log();
            std::size_t count = 0;
            for (std::size_t at = 0; (at = log.find("] reload ", at)) != std::string::npos; ++at)
                ++count;
            return count >= n;
        });
    }
    std::string config_dir_, config_;
    std::unique_ptr<DaemonProcess> daemon_;
};

} // namespace

// A [model] value and the scene file changed, SIGHUP: handctl status shows both; a change
// of what is bound at start is reported as needing a restart.
TEST_F(ReloadTest, SighupAppliesModelValuesAndTheSceneFile) {
    ASSERT_NE(status().find(" kr=0.5 "), std::string::npos) << status();
    ASSERT_EQ(sceneSize(daemon_->unix()), 2);
    writeConfig("kr = 0.25\nkt = 0.75", "max_clients = 50\nhandshake_timeout_ms = 100");
    std::ofstream(daemon_->dir() + "/scene.toml") << kThreeObjects;
    ASSERT_EQ(kill(daemon_->pid(), SIGHUP), 0);
    ASSERT_TRUE(reloadOutcomes(1)) << daemon_->log();
    const std::string s = status();
    EXPECT_NE(s.find(" kr=0.25 "), std::string::npos) << s;
    EXPECT_NE(s.find(" kt=0.75 "), std::string::npos) << s;
    EXPECT_EQ(sceneSize(daemon_->unix()), 3);
    const std::string log = daemon_->log();
    EXPECT_NE(log.find("reload: server.max_clients 100 -> 50: needs a restart, not applied"),
              std::string::npos)
        << log;
    // One of the [server] keys a reload once neither applied nor reported (cli.md #2).
    EXPECT_NE(
        log.find("reload: server.handshake_timeout_ms 2000 -> 100: needs a restart, not applied"),
        std::string::npos)
        << log;
    EXPECT_NE(log.find("kr 0.5 -> 0.25"), std::string::npos) << log;
    EXPECT_NE(log.find("reload done: "), std::string::npos) << log;
    EXPECT_NE(log.find("(3 objects)"), std::string::npos) << log;
    // Still serving, and SIGTERM after a reload still stops it cleanly.
    EXPECT_EQ(daemon_->terminate(SIGTERM), 0) << daemon_->log();
}

// A bad config file, then a bad scene file: each is logged with its file and key, nothing of
// it is applied (not even the good parts), and the daemon keeps running as it was.
TEST_F(ReloadTest, BadFilesOnReloadAreLoggedAndTheRunningConfigKept) {
    writeConfig("kr = \"fast\"", "max_clients = 100");
    ASSERT_EQ(kill(daemon_->pid(), SIGHUP), 0);
    ASSERT_TRUE(reloadOutcomes(1)) << daemon_->log();
    EXPECT_NE(daemon_->log().find("reload failed, the running configuration is kept: " + config_ +
                                  ": model.kr: expected"),
              std::string::npos)
        << daemon_->log();
    EXPECT_NE(status().find(" kr=0.5 "), std::string::npos) << status();

    writeConfig("kr = 0.25", "max_clients = 100");
    std::ofstream(daemon_->dir() + "/scene.toml")
        << "[[object]]\nid = 1\nshape = \"sphere\"\nradius = -1.0\nposition = [0, 0, 0]\n";
    ASSERT_EQ(kill(daemon_->pid(), SIGHUP), 0);
    ASSERT_TRUE(reloadOutcomes(2)) << daemon_->log();
    const std::string log = daemon_->log();
    EXPECT_NE(log.find("reload failed, the running configuration is kept: " + daemon_->dir() +
                       "/scene.toml: object[0].radius"),
              std::string::npos)
        << log;
    EXPECT_NE(status().find(" kr=0.5 "), std::string::npos) << status(); // kr not applied either
    EXPECT_EQ(sceneSize(daemon_->unix()), 2);
    EXPECT_EQ(log.find("reload done"), std::string::npos) << log;
}
