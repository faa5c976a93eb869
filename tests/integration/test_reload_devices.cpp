// The real handd on device specs it must refuse: a spec a start refuses fails a reload with the
// start's own message (devices.md #2), and two devices on one serial port stop the start and
// fail a reload (devices.md #6).
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include "tests/integration/daemon_process.hpp"
#include "tests/integration/fake_process.hpp"
#include "tests/integration/service_helpers.hpp"

using handd::testing::eventually;
using handd::testing::FakeProcess;
using handd::testing::runCommand;
using handd::testing::slurp;
using handd::testing::tempDir;

namespace {

// handd on a config file alone, its devices the file's (DaemonProcess gives a single-hand
// config --glove and --tracker, which would hide the file's), its output in DIR/handd.log.
class ConfigDaemon {
public:
    ConfigDaemon(const std::string& dir, const std::string& config)
        : log_(dir + "/handd.log") {
        pid_ = fork();
        if (pid_ == 0) {
            prctl(PR_SET_PDEATHSIG, SIGKILL); // a test killed by its timeout takes it along
            if (FILE* f = std::fopen(log_.c_str(), "w")) {
                dup2(fileno(f), 1);
                dup2(fileno(f), 2);
            }
            handd::testing::execChild({HANDD_BIN, "--config", config, "--listen",
                                       "unix:" + dir + "/sock", "--realtime-priority", "0"});
        }
    }
    ~ConfigDaemon() { handd::testing::stopChild(pid_, SIGTERM, 5000); }
    ConfigDaemon(const ConfigDaemon&) = delete;
    ConfigDaemon& operator=(const ConfigDaemon&) = delete;

    std::string log() const { return slurp(log_); }
    bool up() const {
        return eventually([&] { return log().find("listening on unix:") != std::string::npos; });
    }
    // SIGHUP, then waits for the reload's outcome line (done or failed), the n-th in the log.
    bool reload(std::size_t n) const {
        if (kill(pid_, SIGHUP) != 0)
            return false;
        return eventually([&] {
            const std::string text = log();
            std::size_t count = 0;
            for (std::size_t at = 0; (at = text.find("] reload ", at)) != std::string::npos; ++at)
                ++count;
            return count >= n;
        });
    }
    int terminate() { return handd::testing::stopChild(pid_, SIGTERM, 10000); }

private:
    std::string log_;
    pid_t pid_ = -1;
};

void write(const std::string& path, const std::string& text) {
    std::ofstream(path) << text;
}

std::string single(const std::string& glove, const std::string& tracker) {
    return "glove = \"" + glove + "\"\n[tracker]\nspec = \"" + tracker + "\"\n";
}

// What handd says when it starts on `config` and stops with exit status 2 (its error, without
// "handd: "); empty, with a test failure, when it does not.
std::string startRefusal(const std::string& config, const std::string& dir) {
    int status = -1;
    const std::string out =
        runCommand(std::string(HANDD_BIN) + " --config " + config + " --listen unix:" + dir +
                       "/start-sock" + " --realtime-priority 0 --duration 1 2>&1",
                   status);
    EXPECT_EQ(WIFEXITED(status) ? WEXITSTATUS(status) : -1, 2) << out;
    const auto at = out.find("handd: ");
    if (at == std::string::npos)
        return {};
    return out.substr(at + 7, out.find('\n', at) - at - 7);
}

} // namespace

// devices.md #2: each bad spec of the audit (an unknown key, an unknown kind, a value out of
// range), given on a reload, fails it with the message the same file gets at start; then a
// valid change of both specs is reported as needing a restart, and no placement change.
TEST(ReloadDevices, ASpecAStartRefusesFailsTheReloadWithTheStartsMessage) {
    const std::string dir = tempDir();
    const std::string config = dir + "/handd.toml";
    const std::string glove = "cyberglove:" + dir + "/no-glove";
    const std::string tracker = "flock:" + dir + "/no-tracker?reset=none";
    write(config, single(glove, tracker));
    ConfigDaemon daemon(dir, config);
    ASSERT_TRUE(daemon.up()) << daemon.log();
    std::size_t reloads = 0;
    for (const std::string& bad :
         {single(glove + "?chanels=22", tracker), single("dataglove:" + dir + "/no-glove", tracker),
          single(glove, tracker + "&birds=0")}) {
        write(config, bad);
        const std::string refused = startRefusal(config, dir);
        ASSERT_FALSE(refused.empty()) << bad;
        ASSERT_TRUE(daemon.reload(++reloads)) << daemon.log();
        EXPECT_NE(daemon.log().find("reload failed, the running configuration is kept: " + refused +
                                    "\n"),
                  std::string::npos)
            << refused << "\n"
            << daemon.log();
    }
    EXPECT_EQ(daemon.log().find("reload done"), std::string::npos) << daemon.log();
    EXPECT_EQ(daemon.log().find("needs a restart"), std::string::npos) << daemon.log();

    write(config, single(glove + "?rate=50", tracker + "&hemisphere=aft"));
    ASSERT_TRUE(daemon.reload(++reloads)) << daemon.log();
    const std::string log = daemon.log();
    EXPECT_NE(log.find("reload: glove " + glove + " -> " + glove +
                       "?rate=50: needs a restart, not applied"),
              std::string::npos)
        << log;
    EXPECT_NE(log.find("reload: tracker " + tracker + " -> " + tracker +
                       "&hemisphere=aft: needs a restart, not applied"),
              std::string::npos)
        << log;
    EXPECT_EQ(log.find("placement changed"), std::string::npos) << log;
    EXPECT_NE(log.find("reload done: nothing changed"), std::string::npos) << log;
    EXPECT_EQ(daemon.terminate(), 0) << daemon.log();
    std::filesystem::remove_all(dir);
}

// devices.md #6, on handd-fake's ptys: a glove and a tracker on one port (the same path, a
// symlink to it), and hand 0's glove with hand 1's tracker, stop handd at start (exit status
// 2, naming both specs and their keys) instead of one of them retrying forever as "busy: held
// by" the daemon itself; a reload to such a file fails. A glove and a tracker on ports of their
// own start and stream.
TEST(ReloadDevices, TwoDevicesOnOneSerialPortStopTheStartAndFailAReload) {
    FakeProcess fake({"--cyberglove", "--flock"});
    const std::string dir = tempDir();
    const std::string config = dir + "/handd.toml";
    const std::string glove = fake.path("cyberglove");
    const std::string port = std::filesystem::canonical(glove).string();
    const std::string link = dir + "/glove-link";
    std::filesystem::create_symlink(glove, link);

    write(config, single("cyberglove:" + glove, "flock:" + glove));
    EXPECT_EQ(startRefusal(config, dir),
              config + ": tracker.spec and " + config + ": glove: \"flock:" + glove +
                  "\" and \"cyberglove:" + glove + "\" name one serial port (" + port +
                  "): a glove and a tracker each need a port of their own");
    write(config, single("cyberglove:" + glove, "flock:" + link));
    EXPECT_EQ(startRefusal(config, dir),
              config + ": tracker.spec and " + config + ": glove: \"flock:" + link +
                  "\" and \"cyberglove:" + glove + "\" name one serial port (" + port +
                  "): a glove and a tracker each need a port of their own");
    write(config, "[[hand]]\nside = \"right\"\nglove = \"cyberglove:" + glove +
                      "\"\ntracker = \"flock:" + fake.path("flock") +
                      "\"\n[[hand]]\nside = \"left\"\nglove = \"cyberglove:" + dir +
                      "/no-glove\"\ntracker = \"fastrak:" + link + "?station=2\"\n");
    EXPECT_EQ(startRefusal(config, dir),
              config + ": hand[1].tracker and " + config + ": hand[0].glove: \"fastrak:" + link +
                  "?station=2\" and \"cyberglove:" + glove + "\" name one serial port (" + port +
                  "): a glove and a tracker each need a port of their own");

    const std::string good = single("cyberglove:" + glove, "flock:" + fake.path("flock"));
    write(config, good);
    ConfigDaemon daemon(dir, config);
    ASSERT_TRUE(daemon.up()) << daemon.log();
    ASSERT_TRUE(eventually([&] {
        const std::string log = daemon.log();
        return log.find("glove cyberglove:" + glove + ": streaming") != std::string::npos &&
               log.find("tracker flock:" + fake.path("flock") + ": streaming") != std::string::npos;
    })) << daemon.log();
    write(config, single("cyberglove:" + glove, "flock:" + link));
    const std::string refused = startRefusal(config, dir);
    ASSERT_TRUE(daemon.reload(1)) << daemon.log();
    EXPECT_NE(
        daemon.log().find("reload failed, the running configuration is kept: " + refused + "\n"),
        std::string::npos)
        << daemon.log();
    EXPECT_EQ(daemon.log().find("busy: held by"), std::string::npos) << daemon.log();
    EXPECT_EQ(daemon.terminate(), 0) << daemon.log();
    std::filesystem::remove_all(dir);
}
