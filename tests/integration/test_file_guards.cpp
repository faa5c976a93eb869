// Files that are not regular, too large or rewritten under a reload, against the real daemon:
// refused at start (exit 2) and on SIGHUP (the running configuration kept, the failure
// counted), while signals and the watchdog are answered whatever a file does.
#include <atomic>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "handd/client.hpp"
#include "tests/integration/daemon_process.hpp"
#include "tests/integration/notify_socket.hpp"

using handd::testing::DaemonProcess;
using handd::testing::NotifySocket;
using handd::testing::runCommand;
using namespace std::chrono_literals;

namespace {

std::string tempDir() {
    char tmpl[] = "/tmp/handd-files-XXXXXX";
    if (mkdtemp(tmpl) == nullptr)
        throw std::runtime_error("mkdtemp failed");
    return tmpl;
}

template <typename F> bool eventually(F condition, std::chrono::milliseconds limit = 10s) {
    const auto deadline = std::chrono::steady_clock::now() + limit;
    while (!condition()) {
        if (std::chrono::steady_clock::now() > deadline)
            return false;
        std::this_thread::sleep_for(50ms);
    }
    return true;
}

std::size_t count(const std::string& text, const std::string& what) {
    std::size_t n = 0;
    for (std::size_t at = 0; (at = text.find(what, at)) != std::string::npos; at += what.size())
        ++n;
    return n;
}

// Resident memory of a process in KiB, from /proc.
long rssKiB(pid_t pid) {
    std::ifstream in("/proc/" + std::to_string(pid) + "/status");
    std::string line;
    while (std::getline(in, line))
        if (line.rfind("VmRSS:", 0) == 0)
            return std::stol(line.substr(6));
    return -1;
}

int sceneSize(const std::string& endpoint) {
    handd::client::Client c;
    c.connect(endpoint);
    handd::v1::Control control;
    control.mutable_status();
    return c.control(control).status().scene().objects_size();
}

// A scene of one object padded with a comment to `bytes`.
std::string paddedScene(std::size_t bytes) {
    std::string scene = "[[object]]\nid = 1\nshape = \"sphere\"\nradius = 0.04\n"
                        "position = [0.0, 0.12, 0.05]\n";
    scene += "#" + std::string(bytes - scene.size() - 2, 'p') + "\n";
    return scene;
}

} // namespace

// Each file handd reads named as a directory, a FIFO, /dev/zero (behind a symlink too) or
// too large: exit 2 with the path and what is wrong, at once (a FIFO used to block the open
// for good, a directory to read as an empty file and start on defaults).
TEST(FileGuards, AtStartWhatIsNotARegularFileOrIsTooLargeIsExit2) {
    const std::string dir = tempDir();
    const std::string sub = dir + "/d", fifo = dir + "/fifo", zero = dir + "/zero";
    mkdir(sub.c_str(), 0700);
    ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
    ASSERT_EQ(symlink("/dev/zero", zero.c_str()), 0);
    const std::string big_config = dir + "/big.toml", big_scene = dir + "/big_scene.toml";
    std::ofstream(big_config) << "[model]\nkr = 0.5\n#" << std::string(300 * 1024, 'c') << "\n";
    std::ofstream(big_scene) << paddedScene((8u << 20) + 1);
    const std::string not_regular = ": not a regular file (";
    const std::vector<std::pair<std::string, std::string>> cases = {
        {"--scene " + sub, sub + not_regular + "a directory) (scene from --scene)"},
        {"--config " + sub, sub + not_regular + "a directory)"},
        {"--hand " + sub, sub + not_regular + "a directory)"},
        {"--calibration " + sub, sub + not_regular + "a directory)"},
        {"--auth-token-file " + sub, sub + not_regular + "a directory)"},
        {"--scene " + fifo, fifo + not_regular + "a FIFO)"},
        {"--config " + fifo, fifo + not_regular + "a FIFO)"},
        {"--hand " + fifo, fifo + not_regular + "a FIFO)"},
        {"--config " + zero, zero + not_regular + "a character device)"},
        {"--scene /dev/zero", "/dev/zero" + not_regular + "a character device)"},
        {"--glove replay:" + fifo + " --tracker replay:" + fifo, fifo + not_regular + "a FIFO)"},
        {"--config " + big_config,
         big_config + ": 307219 bytes, more than the 256 KiB a config file may have"},
        {"--scene " + big_scene,
         big_scene + ": 8388609 bytes, more than the 8 MiB a scene file may have"},
    };
    for (const auto& [args, expect] : cases) {
        int status = 0;
        // A start that blocks is killed after 20 s: exit 137, not a hung test.
        const std::string out = runCommand("timeout -s KILL 20 " + std::string(HANDD_BIN) + " " +
                                               args + " --listen unix:" + dir +
                                               "/s.sock --duration 5 --realtime-priority 0 2>&1",
                                           status);
        EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 2) << args << ": " << out;
        EXPECT_NE(out.find(expect), std::string::npos) << args << ": " << out;
    }
    std::filesystem::remove_all(dir);
}

namespace {

// handd with a config file of kr = 0.5, --status (the status line counts reload failures).
class ReloadGuard : public ::testing::Test {
protected:
    void start(std::vector<std::string> extra = {}) {
        dir_ = tempDir();
        config_ = dir_ + "/handd.toml";
        std::ofstream(config_) << "# written by test_file_guards\n[model]\nkr = 0.5\n";
        std::vector<std::string> args{"--config", config_, "--status", "--realtime-priority", "0"};
        args.insert(args.end(), extra.begin(), extra.end());
        daemon_ = std::make_unique<DaemonProcess>(args);
    }
    std::string status() {
        int status = 0;
        return runCommand(
            std::string(HANDCTL_BIN) + " --connect " + daemon_->unix() + " status 2>&1", status);
    }
    bool krIs(const std::string& value) {
        return status().find(" kr=" + value + " ") != std::string::npos;
    }
    std::size_t outcomes() {
        const std::string log = daemon_->log();
        return count(log, "] reload failed") + count(log, "] reload done") +
               count(log, "] reload partly");
    }
    bool reloadOutcomes(std::size_t n) {
        return eventually([&] { return outcomes() >= n; });
    }
    void sighup() { ASSERT_EQ(kill(daemon_->pid(), SIGHUP), 0); }
    std::string failure(const std::string& what) {
        return "reload failed, the running configuration is kept: " + config_ + ": " + what;
    }
    // A status line counting `n` reload failures was printed.
    bool statusLineCounts(int n) {
        const std::string want = "| reload-fails " + std::to_string(n) + "\n";
        return eventually([&] { return daemon_->log().find(want) != std::string::npos; });
    }
    void TearDown() override {
        daemon_.reset();
        std::filesystem::remove_all(dir_);
    }
    std::string dir_, config_;
    std::unique_ptr<DaemonProcess> daemon_;
};

} // namespace

// The config replaced by a FIFO, then SIGHUP and SIGTERM: the main thread used to sit in
// open() for good, SIGTERM unanswered.
TEST_F(ReloadGuard, AFifoInPlaceOfTheConfigIsRefusedAndSigtermAnswered) {
    start();
    ASSERT_TRUE(krIs("0.5")) << status();
    unlink(config_.c_str());
    ASSERT_EQ(mkfifo(config_.c_str(), 0600), 0);
    sighup();
    ASSERT_TRUE(reloadOutcomes(1)) << daemon_->log();
    EXPECT_NE(daemon_->log().find(failure("not a regular file (a FIFO)")), std::string::npos)
        << daemon_->log();
    EXPECT_TRUE(krIs("0.5")) << status();
    EXPECT_TRUE(statusLineCounts(1)) << daemon_->log();
    const int exit = daemon_->terminate(SIGTERM);
    EXPECT_TRUE(WIFEXITED(exit) && WEXITSTATUS(exit) == 0) << exit << daemon_->log();
}

// A symlink to /dev/zero: the read used to grow RSS by ~200 MB/s and ignore SIGTERM.
TEST_F(ReloadGuard, ASymlinkToDevZeroIsRefusedWithBoundedMemory) {
    start();
    const long before = rssKiB(daemon_->pid());
    unlink(config_.c_str());
    ASSERT_EQ(symlink("/dev/zero", config_.c_str()), 0);
    sighup();
    ASSERT_TRUE(reloadOutcomes(1)) << daemon_->log();
    EXPECT_NE(daemon_->log().find(failure("not a regular file (a character device)")),
              std::string::npos)
        << daemon_->log();
    EXPECT_LT(rssKiB(daemon_->pid()) - before, 32 * 1024);
    EXPECT_TRUE(krIs("0.5")) << status();
    const int exit = daemon_->terminate(SIGTERM);
    EXPECT_TRUE(WIFEXITED(exit) && WEXITSTATUS(exit) == 0) << exit << daemon_->log();
}

// The config made a directory: it used to read as an empty file, reset every parameter to
// its default and log "reload done".
TEST_F(ReloadGuard, AConfigMadeADirectoryKeepsTheParameters) {
    start();
    ASSERT_TRUE(krIs("0.5")) << status();
    unlink(config_.c_str());
    ASSERT_EQ(mkdir(config_.c_str(), 0700), 0);
    sighup();
    ASSERT_TRUE(reloadOutcomes(1)) << daemon_->log();
    EXPECT_NE(daemon_->log().find(failure("not a regular file (a directory)")), std::string::npos)
        << daemon_->log();
    EXPECT_TRUE(krIs("0.5")) << status();
    EXPECT_EQ(daemon_->log().find("reload done"), std::string::npos) << daemon_->log();
    EXPECT_TRUE(statusLineCounts(1)) << daemon_->log();
}

// Over its limit, a config or a scene is refused by its size before it is read; nothing of
// that reload is applied, not even the config's good kr.
TEST_F(ReloadGuard, OversizedConfigAndSceneAreRefusedAndNothingApplied) {
    start();
    std::ofstream(config_) << "[model]\nkr = 0.25\n#" << std::string(300 * 1024, 'c') << "\n";
    sighup();
    ASSERT_TRUE(reloadOutcomes(1)) << daemon_->log();
    EXPECT_NE(daemon_->log().find(failure("307220 bytes, more than the 256 KiB a config file")),
              std::string::npos)
        << daemon_->log();
    EXPECT_TRUE(krIs("0.5")) << status();

    std::ofstream(config_, std::ios::trunc) << "[model]\nkr = 0.25\n";
    const std::string scene = daemon_->dir() + "/scene.toml";
    std::ofstream(scene, std::ios::trunc) << paddedScene((8u << 20) + 1);
    sighup();
    ASSERT_TRUE(reloadOutcomes(2)) << daemon_->log();
    EXPECT_NE(daemon_->log().find(scene + ": 8388609 bytes, more than the 8 MiB a scene file"),
              std::string::npos)
        << daemon_->log();
    EXPECT_TRUE(krIs("0.5")) << status();
    EXPECT_EQ(sceneSize(daemon_->unix()), 2);
    EXPECT_TRUE(statusLineCounts(2)) << daemon_->log();
}

// An empty config is valid TOML, but at a reload it is a rewrite caught half way far more
// often than a wish for every default: refused, and a good file after it is applied.
TEST_F(ReloadGuard, AnEmptyConfigIsRefusedAndTheNextGoodOneApplied) {
    start();
    std::ofstream(config_, std::ios::trunc).close();
    sighup();
    ASSERT_TRUE(reloadOutcomes(1)) << daemon_->log();
    EXPECT_NE(daemon_->log().find(failure("empty (0 bytes)")), std::string::npos) << daemon_->log();
    EXPECT_TRUE(krIs("0.5")) << status();
    std::ofstream(config_, std::ios::trunc) << "[model]\nkr = 0.25\n";
    sighup();
    ASSERT_TRUE(reloadOutcomes(2)) << daemon_->log();
    EXPECT_NE(daemon_->log().find("reload done: kr 0.5 -> 0.25"), std::string::npos)
        << daemon_->log();
    EXPECT_TRUE(krIs("0.25")) << status();
}

// A rewrite in place (truncate, then write 20 ms later) racing SIGHUPs every 40 ms: an empty
// file was applied in 2 of 73 reloads (every parameter back to its default). Now an empty
// read is refused, and a file that changed under its read is read again.
TEST_F(ReloadGuard, ARewriteInPlaceRacingSighupsIsNeverAppliedHalfWritten) {
    start();
    std::atomic<bool> stop{false};
    std::thread writer([&] {
        std::mt19937 random(7);
        for (int i = 0; !stop.load(); ++i) {
            const int fd = open(config_.c_str(), O_WRONLY | O_TRUNC | O_CLOEXEC);
            std::this_thread::sleep_for(20ms);
            const std::string text = "# rewrite " + std::to_string(i) +
                                     "\n[model]\nkr = " + (i % 2 ? "0.25" : "0.75") + "\n";
            EXPECT_EQ(write(fd, text.data(), text.size()), static_cast<ssize_t>(text.size()));
            close(fd);
            std::this_thread::sleep_for(std::chrono::milliseconds(60 + random() % 200));
        }
    });
    for (int i = 0; i < 100; ++i) {
        sighup();
        std::this_thread::sleep_for(40ms);
    }
    stop = true;
    writer.join();
    std::this_thread::sleep_for(3s); // the last reloads' outcomes
    const std::string log = daemon_->log();
    // kr is 0.25 or 0.75 in every complete file: "-> 1" is the default of an empty read.
    EXPECT_EQ(log.find("-> 1"), std::string::npos) << log;
    // Some reloads complete between the rewrites (each takes a few reads of a file that keeps
    // changing; under ASan on a loaded host, a second or more: one was seen in a CI run).
    EXPECT_GE(count(log, "] reload done: kr"), 1u) << log;
    // The rule that catches a rewrite before the empty one does: changed, so read again.
    EXPECT_GE(count(log, "a file changed meanwhile") + count(log, "changed while being read"), 1u)
        << log;
    EXPECT_TRUE(krIs("0.25") || krIs("0.75")) << status();
}

// A read that does not return (the test aid --reload-read-delay-ms stands for a hung file
// system): the reload fails at its 2 s deadline, a SIGHUP meanwhile starts no second read,
// controls are served, and SIGTERM stops the daemon at once.
TEST_F(ReloadGuard, AReadPastItsDeadlineFailsAndSignalsAreStillAnswered) {
    start({"--reload-read-delay-ms", "60000"});
    std::ofstream(config_, std::ios::trunc) << "[model]\nkr = 0.25\n";
    sighup();
    EXPECT_TRUE(krIs("0.5")) << status(); // served while the read hangs
    ASSERT_TRUE(reloadOutcomes(1)) << daemon_->log();
    EXPECT_NE(daemon_->log().find(failure("not read and checked within 2000 ms of the SIGHUP")),
              std::string::npos)
        << daemon_->log();
    sighup();
    ASSERT_TRUE(reloadOutcomes(2)) << daemon_->log();
    EXPECT_NE(daemon_->log().find("the previous reload's read has not returned"), std::string::npos)
        << daemon_->log();
    EXPECT_TRUE(krIs("0.5")) << status();
    EXPECT_TRUE(statusLineCounts(2)) << daemon_->log();
    const int exit = daemon_->terminate(SIGTERM);
    EXPECT_TRUE(WIFEXITED(exit) && WEXITSTATUS(exit) == 0) << exit << daemon_->log();
}

// The watchdog is the main thread's: it keeps pinging for a ticking loop while a reload's
// read hangs, and READY=1 follows the deadline's failure.
TEST_F(ReloadGuard, TheWatchdogIsPingedWhileAReloadReadHangs) {
    const std::string notify_dir = tempDir();
    {
        NotifySocket notify(notify_dir + "/notify");
        setenv("NOTIFY_SOCKET", notify.path().c_str(), 1);
        setenv("WATCHDOG_USEC", "400000", 1);
        start({"--reload-read-delay-ms", "60000"});
        unsetenv("NOTIFY_SOCKET");
        unsetenv("WATCHDOG_USEC");
        while (!notify.next(100ms).empty()) {
        }
        sighup();
        int pings = 0;
        bool reloading = false, ready = false;
        const auto until = std::chrono::steady_clock::now() + 4s;
        while (std::chrono::steady_clock::now() < until && !ready) {
            const std::string m = notify.next(100ms);
            reloading |= m.rfind("RELOADING=1", 0) == 0;
            pings += reloading && m == "WATCHDOG=1";
            ready |= reloading && m.rfind("READY=1", 0) == 0;
        }
        EXPECT_TRUE(reloading);
        EXPECT_TRUE(ready) << daemon_->log();
        EXPECT_GE(pings, 4) << daemon_->log(); // a ping every 200 ms for the 2 s deadline
        daemon_.reset();
    }
    std::filesystem::remove_all(notify_dir);
}
