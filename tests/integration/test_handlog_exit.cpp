// handlog's exit status tells a complete log from one cut short: the daemon killed, stopped or
// dropping a slow logger before --count or --duration is reached is exit 3 with how far it got
// (live and --record); "until the daemon stops" is 0 on its Goodbye SHUTDOWN and 3 without one.
// `play` and `convert` into a closed pipe end with an exit status, not SIGPIPE, and convert's
// error starts a line of its own after the progress bar.
#include <algorithm>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include "tests/integration/daemon_process.hpp"

using namespace handd::testing;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

namespace {

constexpr int kCutShort = 3; // docs/recording.md, "handlog's exit status"

std::string slurp(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

std::size_t lineCount(const std::string& text) {
    return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
}

// handlog in a child of its own: stdout to `out_fd` (or a file in `dir`), stderr to a file.
class Handlog {
public:
    Handlog(const std::string& dir, std::vector<std::string> args, int out_fd = -1)
        : out_(dir + "/handlog.out")
        , err_(dir + "/handlog.err") {
        args.insert(args.begin(), HANDLOG_BIN);
        pid_ = fork();
        if (pid_ == 0) {
            const int out =
                out_fd >= 0 ? out_fd : ::open(out_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
            const int err = ::open(err_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
            dup2(out, 1);
            dup2(err, 2);
            execChild(std::move(args));
        }
    }
    ~Handlog() {
        stopChild(pid_, SIGKILL, 0);
        std::filesystem::remove(out_);
        std::filesystem::remove(err_);
    }
    // The exit status, or -1 when it did not exit within `timeout` (then killed) or died by a
    // signal (-signal).
    int wait(std::chrono::milliseconds timeout = 15s) {
        const auto deadline = Clock::now() + timeout;
        int status = 0;
        while (Clock::now() < deadline) {
            if (waitpid(pid_, &status, WNOHANG) == pid_) {
                pid_ = -1;
                return WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
            }
            std::this_thread::sleep_for(20ms);
        }
        stopChild(pid_, SIGKILL, 0);
        return -1000;
    }
    std::string out() const { return slurp(out_); }
    std::string err() const { return slurp(err_); }
    // Until `n` lines are on stdout (a file), or 10 s.
    bool waitForLines(std::size_t n) const {
        for (const auto deadline = Clock::now() + 10s; Clock::now() < deadline;
             std::this_thread::sleep_for(20ms))
            if (lineCount(out()) >= n)
                return true;
        return false;
    }

private:
    std::string out_, err_;
    pid_t pid_ = -1;
};

std::string configFile(const std::string& dir, const std::string& server_keys) {
    const std::string path = dir + "/handlog_exit.toml";
    std::ofstream(path) << "[server]\n" << server_keys;
    return path;
}

// A folder of the test's own (tests run in parallel), removed at the end.
struct TempFolder {
    TempFolder() {
        char tmpl[] = "/tmp/handlog-exit-XXXXXX";
        if (mkdtemp(tmpl) != nullptr)
            path = tmpl;
    }
    ~TempFolder() { std::filesystem::remove_all(path); }
    std::string path;
};

} // namespace

TEST(HandlogExit, DaemonKilledBeforeTheCountIsCutShort) {
    DaemonProcess d;
    Handlog h(d.dir(), {"--connect", d.unix(), "--every-frame", "--count", "100000", "--contents",
                        "sensors"});
    ASSERT_TRUE(h.waitForLines(100)) << h.err();
    d.terminate(SIGKILL);
    EXPECT_EQ(h.wait(), kCutShort) << h.err();
    const std::string err = h.err();
    const std::size_t lines = lineCount(h.out());
    EXPECT_GE(lines, 100u);
    EXPECT_LT(lines, 100000u);
    EXPECT_NE(err.find("handlog: connection closed\n"), std::string::npos) << err;
    EXPECT_NE(err.find("handlog: log incomplete: the stream ended after " + std::to_string(lines) +
                       " of the 100000 frames asked (--count)\n"),
              std::string::npos)
        << err;
}

TEST(HandlogExit, DaemonStoppedBeforeTheDurationIsCutShort) {
    DaemonProcess d;
    Handlog h(d.dir(),
              {"--connect", d.tcp(), "--every-frame", "--duration", "60", "--contents", "sensors"});
    ASSERT_TRUE(h.waitForLines(100)) << h.err();
    d.terminate(SIGTERM); // its Goodbye SHUTDOWN: still not the 60 s asked
    EXPECT_EQ(h.wait(), kCutShort) << h.err();
    const std::string err = h.err();
    EXPECT_NE(err.find("handlog: server said goodbye: daemon stopping\n"), std::string::npos)
        << err;
    EXPECT_NE(err.find("handlog: log incomplete: the stream ended after "), std::string::npos)
        << err;
    EXPECT_NE(err.find(" of the 60 s asked (--duration), " + std::to_string(lineCount(h.out())) +
                       " frames\n"),
              std::string::npos)
        << err;
}

TEST(HandlogExit, RecordingCutByTheDaemonsDeathIsCutShortAndKept) {
    DaemonProcess d;
    const std::string file = d.dir() + "/cut.hrec";
    {
        Handlog h(d.dir(), {"--connect", d.unix(), "--record", file, "--count", "100000"});
        std::this_thread::sleep_for(1s);
        d.terminate(SIGKILL);
        EXPECT_EQ(h.wait(), kCutShort) << h.err();
        EXPECT_NE(h.err().find(" of the 100000 frames asked (--count)\n"), std::string::npos)
            << h.err();
    }
    // What it received is in the file, whole.
    int status = -1;
    const std::string played =
        runCommand(std::string(HANDLOG_BIN) + " play " + file + " 2>/dev/null", status);
    EXPECT_EQ(WEXITSTATUS(status), 0);
    EXPECT_GT(lineCount(played), 100u);
    std::filesystem::remove(file);
}

TEST(HandlogExit, UntilTheDaemonStopsIsCompleteOnlyWithItsGoodbye) {
    {
        DaemonProcess d;
        Handlog h(d.dir(), {"--connect", d.unix(), "--every-frame", "--contents", "sensors"});
        ASSERT_TRUE(h.waitForLines(100)) << h.err();
        d.terminate(SIGTERM);
        EXPECT_EQ(h.wait(), 0) << h.err();
        EXPECT_EQ(h.err().find("log incomplete"), std::string::npos) << h.err();
    }
    {
        DaemonProcess d;
        Handlog h(d.dir(), {"--connect", d.unix(), "--every-frame", "--contents", "sensors"});
        ASSERT_TRUE(h.waitForLines(100)) << h.err();
        d.terminate(SIGKILL);
        EXPECT_EQ(h.wait(), kCutShort) << h.err();
        EXPECT_NE(h.err().find("handlog: log incomplete: the stream ended without the daemon's "
                               "stop (no Goodbye) after " +
                               std::to_string(lineCount(h.out())) + " frames"),
                  std::string::npos)
            << h.err();
    }
}

TEST(HandlogExit, DroppedAsASlowLoggerIsCutShort) {
    const TempFolder tmp;
    const std::string& dir = tmp.path;
    DaemonProcess d({"--config", configFile(dir, "write_timeout_ms = 300\n")});
    int pipe_fds[2];
    ASSERT_EQ(pipe(pipe_fds), 0);
    // Its stdout is not read for 3 s: handlog blocks in write(), stops reading its socket, and
    // the daemon drops it after 300 ms without a byte taken.
    Handlog h(d.dir(), {"--connect", d.unix(), "--every-frame", "--duration", "60"}, pipe_fds[1]);
    ::close(pipe_fds[1]);
    std::this_thread::sleep_for(3s);
    std::size_t bytes = 0;
    char buf[65536];
    for (ssize_t n; (n = ::read(pipe_fds[0], buf, sizeof buf)) != 0;)
        if (n > 0)
            bytes += static_cast<std::size_t>(n);
        else if (errno != EINTR)
            break;
    ::close(pipe_fds[0]);
    EXPECT_GT(bytes, 0u);
    EXPECT_EQ(h.wait(), kCutShort) << h.err();
    EXPECT_NE(h.err().find(" of the 60 s asked (--duration), "), std::string::npos) << h.err();
    EXPECT_NE(d.log().find("dropped"), std::string::npos) << d.log();
}

TEST(HandlogExit, CountAndDurationReachedAreZero) {
    DaemonProcess d;
    Handlog count(d.dir(), {"--connect", d.unix(), "--every-frame", "--count", "50"});
    EXPECT_EQ(count.wait(), 0) << count.err();
    EXPECT_EQ(lineCount(count.out()), 50u);
    Handlog duration(d.dir(),
                     {"--connect", d.unix(), "--duration", "0.5", "--contents", "sensors"});
    EXPECT_EQ(duration.wait(), 0) << duration.err();
    EXPECT_EQ(duration.err().find("log incomplete"), std::string::npos) << duration.err();
}

// `handlog play FILE | head`: the reader gone, exit 1 and no message, not death by SIGPIPE.
TEST(HandlogExit, PlayIntoAClosedPipeIsExitOneWithoutAMessage) {
    const TempFolder tmp;
    const std::string& dir = tmp.path;
    for (const char* all : {"", "--all-objects"}) {
        int pipe_fds[2];
        ASSERT_EQ(pipe(pipe_fds), 0);
        ::close(pipe_fds[0]); // the reader has left before the first line
        std::vector<std::string> args = {"play", HANDD_SOURCE_DIR "/tests/data/roll-sphere.hdr"};
        if (*all)
            args.emplace_back(all);
        Handlog h(dir, args, pipe_fds[1]);
        ::close(pipe_fds[1]);
        EXPECT_EQ(h.wait(), 1) << all << ": " << h.err();
        EXPECT_EQ(h.err().find("handlog:"), std::string::npos) << all << ": " << h.err();
    }
}

// convert says what it wrote on stderr: a stderr whose reader left does not kill it.
TEST(HandlogExit, ConvertWithAClosedStderrStillConverts) {
    const TempFolder tmp;
    const std::string csv = tmp.path + "/handlog_exit.csv";
    int pipe_fds[2];
    ASSERT_EQ(pipe(pipe_fds), 0);
    ::close(pipe_fds[0]);
    const pid_t pid = fork();
    if (pid == 0) {
        dup2(pipe_fds[1], 2);
        execChild(
            {HANDLOG_BIN, "convert", HANDD_SOURCE_DIR "/tests/data/roll-sphere.hdr", "--csv", csv});
    }
    ::close(pipe_fds[1]);
    int status = 0;
    ASSERT_EQ(waitpid(pid, &status, 0), pid);
    EXPECT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status);
    EXPECT_EQ(WEXITSTATUS(status), 0);
    EXPECT_EQ(lineCount(slurp(csv)), 44u); // the header and the recording's 43 frames
}

// A recording cut inside its last record: the progress bar drawn so far ends its line before
// the error is said.
TEST(HandlogExit, ConvertsErrorStartsALineAfterTheProgressBar) {
    DaemonProcess d;
    const std::string file = d.dir() + "/long.hrec";
    {
        Handlog rec(d.dir(), {"--connect", d.unix(), "--record", file, "--count", "2000",
                              "--contents", "sensors"});
        ASSERT_EQ(rec.wait(), 0) << rec.err();
    }
    std::filesystem::resize_file(file, std::filesystem::file_size(file) - 3);
    Handlog convert(d.dir(), {"convert", file, "--csv", d.dir() + "/long.csv"});
    EXPECT_EQ(convert.wait(), 1);
    const std::string err = convert.err();
    EXPECT_NE(err.find("%"), std::string::npos) << "the bar was drawn: " << err;
    EXPECT_NE(err.find("%\nhandlog: recording truncated inside a record\n"), std::string::npos)
        << err;
    std::filesystem::remove(file);
    std::filesystem::remove(d.dir() + "/long.csv");
}

// Why a recording cannot be read, as handd says it of its own files.
TEST(HandlogExit, PlaySaysWhyItCannotOpenARecording) {
    const TempFolder tmp;
    const std::string& dir = tmp.path;
    const std::string missing = dir + "/missing.hrec";
    for (const auto& [args, said] : std::vector<std::pair<std::vector<std::string>, std::string>>{
             {{"play", missing},
              missing + ": cannot open the recording: No such file or directory"},
             {{"convert", missing, "--csv", dir + "/x.csv"},
              missing + ": cannot open the recording: No such file or directory"},
             {{"play", dir}, dir + ": not a regular file (a directory)"}}) {
        Handlog h(dir, args);
        EXPECT_EQ(h.wait(), 1) << args[1];
        EXPECT_EQ(h.err(), "handlog: " + said + "\n");
    }
}
