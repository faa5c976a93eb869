// handd-web against RLIMIT_NOFILE: the soft limit raised to --max-connections at start, the cap
// lowered (with a warning) when the hard limit is lower, and accept's back-off when the
// descriptors run out all the same.
#include <chrono>
#include <fstream>
#include <regex>
#include <sstream>
#include <thread>
#include <vector>

#include <dirent.h>
#include <sys/resource.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include "tests/integration/daemon_process.hpp"
#include "tests/web/gateway_process.hpp"

namespace handd::testing {
namespace {

// The soft RLIMIT_NOFILE of `pid`, from /proc (0 if unreadable).
unsigned long softFileLimit(pid_t pid) {
    std::ifstream in("/proc/" + std::to_string(pid) + "/limits");
    std::string line;
    while (std::getline(in, line))
        if (line.rfind("Max open files", 0) == 0) {
            std::istringstream fields(line.substr(14));
            unsigned long soft = 0;
            fields >> soft;
            return soft;
        }
    return 0;
}

std::size_t openDescriptors(pid_t pid) {
    std::size_t n = 0;
    DIR* d = opendir(("/proc/" + std::to_string(pid) + "/fd").c_str());
    if (d == nullptr)
        return 0;
    while (const dirent* e = readdir(d))
        n += e->d_name[0] != '.';
    closedir(d);
    return n;
}

// Waits up to `ms` for `text` in the gateway's log.
bool logShows(const GatewayProcess& gateway, const std::string& text, int ms = 10000) {
    for (int waited = 0; waited < ms; waited += 50) {
        if (gateway.log().find(text) != std::string::npos)
            return true;
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    return false;
}

void raiseOwnLimit(rlim_t want) {
    rlimit limit{};
    getrlimit(RLIMIT_NOFILE, &limit);
    if (limit.rlim_cur < want && limit.rlim_max >= want) {
        limit.rlim_cur = want;
        setrlimit(RLIMIT_NOFILE, &limit);
    }
}

class WebFileLimit : public ::testing::Test {
protected:
    static void SetUpTestSuite() { daemon_ = new DaemonProcess(); }
    static void TearDownTestSuite() {
        delete daemon_;
        daemon_ = nullptr;
    }
    static DaemonProcess* daemon_;
};
DaemonProcess* WebFileLimit::daemon_ = nullptr;

TEST_F(WebFileLimit, TheSoftLimitIsRaisedToWhatMaxConnectionsNeeds) {
    rlimit own{};
    getrlimit(RLIMIT_NOFILE, &own);
    if (own.rlim_max != RLIM_INFINITY && own.rlim_max < 5000)
        GTEST_SKIP() << "the hard RLIMIT_NOFILE here is " << own.rlim_max;
    // A login shell's soft limit, the default --max-connections 4096.
    GatewayProcess gateway(daemon_->unix(), {}, {1024, 0});
    EXPECT_GE(softFileLimit(gateway.pid()), 4096u + 32u) << gateway.log();
    EXPECT_EQ(gateway.log().find("warning"), std::string::npos) << gateway.log();
}

TEST_F(WebFileLimit, BelowTheHardLimitTheCapIsLoweredAndClosesAtAccept) {
    raiseOwnLimit(1024);
    // Every connection here is this test's, one peer: its own bound out of the way.
    GatewayProcess gateway(daemon_->unix(), {"--max-connections-per-peer", "1000"}, {128, 128});
    // 128 descriptors less the gateway's own 32.
    EXPECT_NE(gateway.log().find("warning: --max-connections 4096 needs 4128 descriptors, but "
                                 "RLIMIT_NOFILE allows 128"),
              std::string::npos)
        << gateway.log();
    EXPECT_NE(gateway.log().find("at most 96 connections"), std::string::npos) << gateway.log();
    std::vector<int> idle;
    for (int i = 0; i < 110; ++i)
        idle.push_back(rawConnect(gateway.port()));
    for (const int fd : idle)
        ASSERT_GE(fd, 0);
    // Beyond the lowered cap they are closed at accept, as --max-connections says: the
    // descriptors never run out.
    EXPECT_TRUE(logShows(gateway, "connection refused: at max_connections")) << gateway.log();
    int closed = 0;
    for (const int fd : idle)
        closed += closedByServer(fd, 20);
    EXPECT_GE(closed, 110 - 96);
    EXPECT_EQ(gateway.log().find("accept failed"), std::string::npos) << gateway.log();
    for (const int fd : idle)
        ::close(fd);
    for (int i = 0; i < 100 && httpStatus(httpGet(gateway.port(), "/")) != 200; ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
    EXPECT_EQ(httpStatus(httpGet(gateway.port(), "/")), 200);
}

// The descriptors run out before --max-connections (here: the limit lowered under the running
// gateway): accepting pauses, the log says so once, and once descriptors are back the
// waiting connections are served, the spell's count logged.
TEST_F(WebFileLimit, OutOfDescriptorsAcceptingPausesInsteadOfSpinning) {
#ifdef HANDD_SANITIZER_SLOWDOWN
    // UBSan's vptr check probes an object's memory through a pipe: out of descriptors the
    // pipe fails, and it takes the first exception the gateway catches (its source's
    // reconnect) for one with an invalid vptr, and stops it. The release build runs this.
    GTEST_SKIP() << "UBSan needs descriptors of its own";
#endif
    raiseOwnLimit(1024);
    GatewayProcess gateway(daemon_->unix());
    ASSERT_EQ(httpStatus(httpGet(gateway.port(), "/")), 200);
    rlimit before{};
    ASSERT_EQ(prlimit(gateway.pid(), RLIMIT_NOFILE, nullptr, &before), 0);
    rlimit tight = before;
    tight.rlim_cur = openDescriptors(gateway.pid()) + 4;
    ASSERT_EQ(prlimit(gateway.pid(), RLIMIT_NOFILE, &tight, nullptr), 0);
    std::vector<int> waiting;
    for (int i = 0; i < 40; ++i)
        waiting.push_back(rawConnect(gateway.port()));
    EXPECT_TRUE(logShows(gateway, "accepting paused until descriptors free up")) << gateway.log();
    // Two seconds out of descriptors: a spinning loop fails millions of accepts meanwhile.
    std::this_thread::sleep_for(std::chrono::seconds(2));
    ASSERT_EQ(prlimit(gateway.pid(), RLIMIT_NOFILE, &before, nullptr), 0);
    ASSERT_TRUE(logShows(gateway, "accepting again after")) << gateway.log();
    const std::string log = gateway.log();
    std::smatch m;
    ASSERT_TRUE(
        std::regex_search(log, m, std::regex("accepting again after (\\d+) failed accepts")))
        << log;
    const unsigned long failures = std::stoul(m[1]);
    EXPECT_GE(failures, 2u); // paused more than once: 2 s at a pause of at most 0.5 s
    EXPECT_LE(failures, 200u) << log;
    // One line per spell, not a line per thousand failures.
    std::size_t lines = 0;
    for (auto at = log.find("accept failed"); at != std::string::npos;
         at = log.find("accept failed", at + 1))
        ++lines;
    EXPECT_EQ(lines, 1u) << log;
    EXPECT_EQ(httpStatus(httpGet(gateway.port(), "/")), 200);
    for (const int fd : waiting)
        ::close(fd);
}

} // namespace
} // namespace handd::testing
