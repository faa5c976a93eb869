// Recording files that fail through the real handd: /dev/full (logged once, the state and
// rec-drops in the status line and in STATUS=, the daemon serving, exit 1), FIFOs whose
// reader stops (the stop within its bound, saying what was not written), a FIFO with no
// reader (exit 2), a full file system (RLIMIT_FSIZE) and the replay of what it left, saying
// where it was cut.
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>
#include <thread>

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include "handd/client.hpp"
#include "tests/integration/daemon_process.hpp"

using namespace handd;
using namespace handd::testing;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

namespace {

struct Outcome {
    int exit_code = -1;
    std::string output;
};

Outcome runShell(const std::string& command) {
    int status = 0;
    Outcome o;
    o.output = runCommand(command + " 2>&1", status);
    o.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return o;
}

std::string temp(const std::string& name) {
    return ::testing::TempDir() + name;
}

std::size_t count(const std::string& text, const std::string& what) {
    std::size_t n = 0;
    for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1))
        ++n;
    return n;
}

bool eventually(const std::function<bool()>& done, std::chrono::seconds within = 20s) {
    const auto until = Clock::now() + within;
    while (Clock::now() < until) {
        if (done())
            return true;
        std::this_thread::sleep_for(100ms);
    }
    return done();
}

// The rec-drops figures of the status lines in `log`, in order.
std::vector<std::uint64_t> recDrops(const std::string& log) {
    std::vector<std::uint64_t> out;
    static const std::regex re("rec-drops ([0-9]+)");
    for (auto it = std::sregex_iterator(log.begin(), log.end(), re); it != std::sregex_iterator();
         ++it)
        out.push_back(std::stoull((*it)[1].str()));
    return out;
}

// A FIFO this test reads from (non-blocking), or not at all.
class Fifo {
public:
    explicit Fifo(const std::string& name)
        : path_(temp(name)) {
        ::unlink(path_.c_str());
        EXPECT_EQ(::mkfifo(path_.c_str(), 0600), 0);
    }
    ~Fifo() {
        if (reader_ >= 0)
            ::close(reader_);
        ::unlink(path_.c_str());
    }
    const std::string& path() const { return path_; }
    void openReader() { reader_ = ::open(path_.c_str(), O_RDONLY | O_NONBLOCK); }

private:
    std::string path_;
    int reader_ = -1;
};

// systemd's end of $NOTIFY_SOCKET: one datagram per sd_notify call.
class NotifySocket {
public:
    explicit NotifySocket(std::string path)
        : path_(std::move(path)) {
        ::unlink(path_.c_str());
        fd_ = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
        sockaddr_un a{};
        a.sun_family = AF_UNIX;
        path_.copy(a.sun_path, sizeof(a.sun_path) - 1);
        EXPECT_EQ(::bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof(a)), 0);
        const timeval tv{0, 200'000};
        ::setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof(tv));
    }
    ~NotifySocket() {
        ::close(fd_);
        ::unlink(path_.c_str());
    }
    const std::string& path() const { return path_; }
    std::string next() { // "" after 200 ms without one
        char buf[4096];
        const ssize_t n = ::recv(fd_, buf, sizeof(buf), 0);
        return n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : std::string();
    }

private:
    std::string path_;
    int fd_ = -1;
};

bool exitedWith(int status, int code) {
    return WIFEXITED(status) && WEXITSTATUS(status) == code;
}

} // namespace

class DevFull : public ::testing::TestWithParam<std::pair<const char*, const char*>> {};

// /dev/full takes nothing: the failure is logged once with the path and the error, the
// status line says so and counts every record lost, clients are served on, and the stop
// exits 1 naming the failed recording.
TEST_P(DevFull, IsLoggedOnceCountedInTheStatusAndTheDaemonServes) {
    const auto [flag, word] = GetParam();
    DaemonProcess d({flag, "/dev/full", "--status", "--realtime-priority", "0"});
    const std::string failed = std::string("(") + word + " failed: ENOSPC)";
    ASSERT_TRUE(eventually([&] { return count(d.log(), failed) >= 3; })) << d.log();
    const std::vector<std::uint64_t> drops = recDrops(d.log());
    ASSERT_GE(drops.size(), 3u);
    EXPECT_GT(drops.back(), drops[drops.size() - 3]) << "rec-drops grows: " << d.log();

    client::Client c;
    c.connect(d.unix());
    v1::ServerMessage m;
    int frames = 0;
    for (int i = 0; i < 200 && frames < 50; ++i)
        frames += c.next(m, 100ms) && m.has_frame() ? 1 : 0;
    EXPECT_EQ(frames, 50) << "the daemon keeps serving";

    const int status = d.terminate(SIGTERM);
    const std::string log = d.log();
    EXPECT_TRUE(exitedWith(status, 1)) << status << "\n" << log;
    EXPECT_EQ(count(log, "/dev/full: write failed: No space left on device (ENOSPC) after "), 1u)
        << "logged once: " << log;
    EXPECT_NE(log.find("stopped; exit status 1: "), std::string::npos) << log;
}

// `systemctl status` shows STATUS=: the failed recording is there, sent when it failed.
TEST(RecordingSinks, SystemdStatusShowsAFailedRecording) {
    NotifySocket notify(temp("sinks_notify.sock"));
    ::setenv("NOTIFY_SOCKET", notify.path().c_str(), 1); // inherited by the daemon only
    DaemonProcess d({"--record-input", "/dev/full", "--realtime-priority", "0"});
    ::unsetenv("NOTIFY_SOCKET");
    std::string status;
    for (int i = 0; i < 100 && status.empty(); ++i) {
        const std::string m = notify.next();
        if (m.find("STATUS=") != std::string::npos && m.find("; rec-drops ") != std::string::npos &&
            m.find(" (input failed: ENOSPC)") != std::string::npos)
            status = m;
    }
    EXPECT_FALSE(status.empty()) << d.log();
}

INSTANTIATE_TEST_SUITE_P(RecordingSinks, DevFull,
                         ::testing::Values(std::make_pair("--record-input", "input"),
                                           std::make_pair("--record-frames", "frames")));

// Both recordings to FIFOs whose reader opened them and never reads: each is said stalled,
// and SIGTERM still ends the daemon within its bound (1 s for the recorders; asserted only
// under a generous 5 s), saying what could not be written.
TEST(RecordingSinks, SigtermWithStalledFifoReadersEndsWithinTheStopBound) {
    Fifo input("sinks_input.fifo"), frames("sinks_frames.fifo");
    input.openReader();
    frames.openReader();
    DaemonProcess d({"--record-input", input.path(), "--record-frames", frames.path(), "--status",
                     "--realtime-priority", "0"});
    ASSERT_TRUE(eventually([&] {
        const std::string log = d.log();
        return log.find("input recording " + input.path() + ": stalled") != std::string::npos &&
               log.find("frame recording " + frames.path() + ": stalled") != std::string::npos;
    })) << d.log();
    EXPECT_TRUE(eventually([&] {
        return d.log().find("(input stalled, frames stalled)") != std::string::npos;
    })) << d.log();

    const auto start = Clock::now();
    const int status = d.terminate(SIGTERM);
    const auto took = Clock::now() - start;
    const std::string log = d.log();
    EXPECT_TRUE(exitedWith(status, 1)) << status << "\n" << log;
    EXPECT_LT(took, 5s) << log;
    for (const std::string& kind :
         {"input recording " + input.path(), "frame recording " + frames.path()}) {
        EXPECT_NE(log.find(kind + ": the stop gave up after 1000 ms: "), std::string::npos)
            << kind << "\n"
            << log;
    }
    EXPECT_NE(log.find("records could not be written before the stop's 1000 ms ran out"),
              std::string::npos)
        << log;
}

// A FIFO nobody reads is refused at once, naming the flag and the file (exit 2), instead of
// hanging in open() with the listeners bound. `timeout` turns a hang into a failure.
TEST(RecordingSinks, AFifoWithoutAReaderIsRefusedAtStart) {
    Fifo fifo("sinks_noreader.fifo");
    for (const char* flag : {"--record-input", "--record-frames"}) {
        const Outcome run =
            runShell("timeout -s KILL 20 " + std::string(HANDD_BIN) +
                     " --glove sim:demo --tracker sim:demo --duration 10 --listen unix:" +
                     temp("sinks_noreader.sock") + " " + flag + " " + fifo.path());
        EXPECT_EQ(run.exit_code, 2) << flag << "\n" << run.output;
        EXPECT_NE(run.output.find(std::string("handd: ") + flag + " " + fifo.path() +
                                  ": a FIFO with no reader"),
                  std::string::npos)
            << run.output;
    }
}

// A recorder's file is its own: the two recorders on one file (here by two spellings of one
// path), or the frames over the recording being replayed (through a symlink to it), are
// refused at start, and the replayed file is left as it was. (Before, both ran: the frames
// overwrote the recording, or the two recorders wrote one corrupt file, each logging its
// records written, exit 0.)
TEST(RecordingSinks, ARecorderOnAnotherRecordersFileOrOnTheReplayedFileIsRefused) {
    const std::string dir = temp("");
    const std::string rec = temp("sinks_own.rec");
    const std::string H = "timeout -s KILL 20 " + std::string(HANDD_BIN) +
                          " --listen unix:" + temp("sinks_own.sock") + " --realtime-priority 0";
    ASSERT_EQ(
        runShell(H + " --glove sim:demo --tracker sim:demo --duration 0.3 --record-input " + rec)
            .exit_code,
        0);
    const std::string before = [&] {
        std::ifstream in(rec, std::ios::binary);
        return std::string(std::istreambuf_iterator<char>(in), {});
    }();
    ASSERT_FALSE(before.empty());

    std::filesystem::remove(temp("sinks_both.rec"));
    Outcome run =
        runShell(H + " --glove sim:demo --tracker sim:demo --duration 0.3 --record-input " +
                 temp("sinks_both.rec") + " --record-frames " + dir + "./sinks_both.rec");
    EXPECT_EQ(run.exit_code, 2) << run.output;
    EXPECT_NE(run.output.find("are one file: each recorder needs a file of its own"),
              std::string::npos)
        << run.output;

    const std::string link = temp("sinks_own_link.rec");
    std::filesystem::remove(link);
    std::filesystem::create_symlink(rec, link);
    run = runShell(H + " --glove replay:" + link + " --tracker replay:" + link +
                   " --record-frames " + rec);
    EXPECT_EQ(run.exit_code, 2) << run.output;
    EXPECT_NE(run.output.find("is the recording being replayed"), std::string::npos) << run.output;
    std::ifstream in(rec, std::ios::binary);
    EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in), {}), before);
}

// A file system that fills (a 64 KiB file-size limit, SIGXFSZ ignored: the kernel takes part
// of a write, then EFBIG): the recording ends there, logged with the error, exit 1. Its replay
// plays what it has and says where it was cut and by how much, at the start and at the end.
TEST(RecordingSinks, AFullFileSystemEndsTheRecordingAndItsReplaySaysWhereItWasCut) {
    const std::string rec = temp("sinks_full.rec");
    ::unlink(rec.c_str());
    const Outcome run = runShell(
        "bash -c 'trap \"\" XFSZ; ulimit -f 64; exec " + std::string(HANDD_BIN) +
        " --glove sim:demo --tracker sim:demo --realtime-priority 0 --duration 4 --listen unix:" +
        temp("sinks_full.sock") + " --record-input " + rec + "'");
    EXPECT_EQ(run.exit_code, 1) << run.output;
    EXPECT_EQ(count(run.output, rec + ": write failed: File too large (EFBIG) after 65536 bytes"),
              1u)
        << run.output;
    struct stat st {};
    ASSERT_EQ(::stat(rec.c_str(), &st), 0);
    ASSERT_EQ(st.st_size, 65536);

    const Outcome replay =
        runShell(std::string(HANDD_BIN) + " --glove replay:" + rec + " --tracker replay:" + rec +
                 " --realtime-priority 0 --duration 60 --listen unix:" + temp("sinks_replay.sock"));
    EXPECT_EQ(replay.exit_code, 0) << replay.output;
    std::smatch m;
    const std::regex warning(rec + " is truncated: the last record, at byte ([0-9]+), has ([0-9]+) "
                                   "of its ([0-9]+) bytes \\(([0-9]+) cut\\)");
    ASSERT_TRUE(std::regex_search(replay.output, m, warning)) << replay.output;
    const auto offset = std::stoull(m[1].str()), have = std::stoull(m[2].str()),
               size = std::stoull(m[3].str()), cut = std::stoull(m[4].str());
    EXPECT_EQ(offset + have, 65536u) << "the cut record reaches the end of the file";
    EXPECT_EQ(have + cut, size);
    EXPECT_GT(cut, 0u);
    EXPECT_NE(replay.output.find("replay finished (the recording is truncated: " + rec +
                                 ": the last record, at byte " + m[1].str()),
              std::string::npos)
        << replay.output;
}

// A recording cut by hand, 7 bytes short: the replay says exactly that.
TEST(RecordingSinks, AReplayOfACutRecordingSaysHowManyBytesAreMissing) {
    const std::string rec = temp("sinks_cut.rec");
    const Outcome made = runShell(std::string(HANDD_BIN) +
                                  " --glove sim:demo --tracker sim:demo --realtime-priority 0 "
                                  "--duration 0.5 --rate 200 --listen unix:" +
                                  temp("sinks_cut.sock") + " --record-input " + rec);
    ASSERT_EQ(made.exit_code, 0) << made.output;
    struct stat st {};
    ASSERT_EQ(::stat(rec.c_str(), &st), 0);
    ASSERT_EQ(::truncate(rec.c_str(), st.st_size - 7), 0);
    const Outcome replay = runShell(
        std::string(HANDD_BIN) + " --glove replay:" + rec + " --tracker replay:" + rec +
        " --realtime-priority 0 --duration 60 --listen unix:" + temp("sinks_cut_replay.sock"));
    EXPECT_EQ(replay.exit_code, 0) << replay.output;
    EXPECT_NE(replay.output.find(rec + " is truncated: the last record, at byte "),
              std::string::npos)
        << replay.output;
    EXPECT_NE(replay.output.find(" bytes (7 cut); it plays the "), std::string::npos)
        << replay.output;
    EXPECT_NE(replay.output.find("replay finished (the recording is truncated: "),
              std::string::npos)
        << replay.output;
}
