// handd as systemd runs it, through the real binary: notify (READY, STATUS, WATCHDOG, STOPPING),
// socket activation, SIGTERM with a recording, SIGPIPE, the threads' names and real-time
// priorities (SIGHUP reload: test_service_reload.cpp).
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <fcntl.h>
#include <netinet/in.h>
#include <sched.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <google/protobuf/io/coded_stream.h>
#include <google/protobuf/io/zero_copy_stream_impl.h>
#include <gtest/gtest.h>

#include "handd/client.hpp"
#include "tests/integration/daemon_process.hpp"
#include "tests/integration/notify_socket.hpp"
#include "tests/integration/service_helpers.hpp"

using handd::testing::DaemonProcess;
using handd::testing::eventually;
using handd::testing::handctl;
using handd::testing::NotifySocket;
using handd::testing::runCommand;
using handd::testing::slurp;
using handd::testing::tempDir;
using namespace std::chrono_literals;

namespace {

// handd started as a service manager would: its own environment, some fds in place
// (`fds[i]` becomes fd 3 + i, as sd_listen_fds expects), stderr and stdout to `out_fd`.
pid_t spawn(const std::vector<std::string>& args, const std::vector<std::string>& env,
            const std::vector<int>& fds, int out_fd, const std::string& fd_names = "") {
    const pid_t pid = fork();
    if (pid != 0)
        return pid;
    for (const auto& kv : env)
        putenv(const_cast<char*>(kv.c_str()));
    if (!fds.empty()) {
        // Above the target range first, so that no dup2 overwrites a source still needed.
        std::vector<int> high;
        for (int fd : fds)
            high.push_back(fcntl(fd, F_DUPFD, 100));
        for (std::size_t i = 0; i < high.size(); ++i)
            dup2(high[i], 3 + static_cast<int>(i));
        setenv("LISTEN_FDS", std::to_string(fds.size()).c_str(), 1);
        setenv("LISTEN_PID", std::to_string(getpid()).c_str(), 1);
        if (!fd_names.empty())
            setenv("LISTEN_FDNAMES", fd_names.c_str(), 1);
    }
    dup2(out_fd, 1);
    dup2(out_fd, 2);
    std::vector<char*> argv;
    for (const auto& a : args)
        argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
}

// The exit status after `signal`, or -1 when it did not exit within 10 s (then killed).
int stop(pid_t pid, int signal) {
    kill(pid, signal);
    int status = 0;
    for (int i = 0; i < 200; ++i) {
        if (waitpid(pid, &status, WNOHANG) == pid)
            return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
        std::this_thread::sleep_for(50ms);
    }
    kill(pid, SIGKILL);
    waitpid(pid, &status, 0);
    return -1;
}

bool alive(pid_t pid) {
    int status = 0;
    return waitpid(pid, &status, WNOHANG) == 0;
}

std::vector<std::string> simArgs() {
    return {HANDD_BIN, "--glove", "sim:roll-sphere",     "--tracker", "sim:roll-sphere",
            "--rate",  "500",     "--realtime-priority", "0"};
}

// Frames of a --record-frames file with the wall time cleared (a replay cannot repeat it).
std::vector<std::string> frames(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    google::protobuf::io::IstreamInputStream raw(&in);
    google::protobuf::io::CodedInputStream coded(&raw);
    coded.SetTotalBytesLimit(1 << 30);
    std::vector<std::string> out;
    std::uint32_t size = 0;
    while (coded.ReadVarint32(&size)) {
        std::string bytes;
        if (!coded.ReadString(&bytes, static_cast<int>(size)))
            break;
        handd::v1::Frame frame;
        if (!frame.ParseFromString(bytes))
            break;
        frame.set_tick_wall_ns(0);
        out.push_back(frame.SerializeAsString());
    }
    return out;
}

} // namespace

// READY only once the sockets accept (a client connects at once, no retry), STATUS with the
// devices, WATCHDOG pings while the loop ticks, STOPPING on SIGTERM, exit 0.
TEST(Service, NotifiesReadyStatusWatchdogAndStopping) {
    const std::string dir = tempDir();
    NotifySocket notify(dir + "/notify");
    const std::string sock = dir + "/handd.sock", log = dir + "/handd.log";
    const int out = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
    auto args = simArgs();
    args.insert(args.end(), {"--listen", "unix:" + sock});
    const pid_t pid =
        spawn(args, {"NOTIFY_SOCKET=" + notify.path(), "WATCHDOG_USEC=400000"}, {}, out);
    close(out);
    std::string ready;
    for (int i = 0; i < 100 && ready.empty(); ++i) {
        const std::string m = notify.next(100ms);
        if (m.rfind("READY=1\n", 0) == 0)
            ready = m;
    }
    ASSERT_FALSE(ready.empty()) << slurp(log);
    {
        handd::client::Client c; // no retry: READY means it accepts
        EXPECT_NO_THROW(c.connect("unix:" + sock)) << slurp(log);
    }
    EXPECT_NE(ready.find("\nSTATUS=glove sim:roll-sphere"), std::string::npos) << ready;
    int pings = 0;
    bool connected_status = false;
    for (int i = 0; i < 100 && (pings < 3 || !connected_status); ++i) {
        const std::string m = notify.next(100ms);
        pings += m == "WATCHDOG=1";
        connected_status |= m.find("STATUS=glove sim:roll-sphere connected, tracker "
                                   "sim:roll-sphere connected; loop") != std::string::npos;
    }
    EXPECT_GE(pings, 3) << slurp(log);
    EXPECT_TRUE(connected_status) << slurp(log);
    kill(pid, SIGTERM);
    std::string stopping;
    for (int i = 0; i < 100 && stopping.empty(); ++i) {
        const std::string m = notify.next(100ms);
        if (m.rfind("STOPPING=1", 0) == 0)
            stopping = m;
    }
    EXPECT_FALSE(stopping.empty());
    EXPECT_EQ(stop(pid, SIGTERM), 0) << slurp(log);
    EXPECT_NE(slurp(log).find("watchdog: a ping every 200 ms"), std::string::npos) << slurp(log);
}

// Sockets bound by "systemd" (this test) are served as they are: TCP and Unix, identified by
// kind, Unix peers authorised by uid as on the daemon's own socket; no listener of its own;
// the Unix socket's path is left to its owner at exit.
TEST(Service, SocketActivationServesThePassedSockets) {
    const std::string dir = tempDir();
    const int tcp = socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in in{};
    in.sin_family = AF_INET;
    in.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    ASSERT_EQ(bind(tcp, reinterpret_cast<sockaddr*>(&in), sizeof(in)), 0);
    ASSERT_EQ(listen(tcp, 16), 0);
    socklen_t len = sizeof(in);
    getsockname(tcp, reinterpret_cast<sockaddr*>(&in), &len);
    const int port = ntohs(in.sin_port);
    const std::string path = dir + "/activated.sock";
    const int un = socket(AF_UNIX, SOCK_STREAM, 0);
    sockaddr_un ua{};
    ua.sun_family = AF_UNIX;
    path.copy(ua.sun_path, sizeof(ua.sun_path) - 1);
    ASSERT_EQ(bind(un, reinterpret_cast<sockaddr*>(&ua), sizeof(ua)), 0);
    ASSERT_EQ(listen(un, 16), 0);

    const std::string log = dir + "/handd.log";
    const int out = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
    const pid_t pid = spawn(simArgs(), {}, {tcp, un}, out, "handd-tcp:handd-unix");
    close(out);
    close(tcp);
    close(un);
    const std::string tcp_ep = "tcp://127.0.0.1:" + std::to_string(port);
    ASSERT_TRUE(eventually([&] {
        try {
            handd::client::Client a, b;
            a.connect(tcp_ep);
            b.connect("unix:" + path);
            return true;
        } catch (const std::exception&) {
            return !alive(pid) ? true : false;
        }
    })) << slurp(log);
    ASSERT_TRUE(alive(pid)) << slurp(log);
    // Control over the passed Unix socket: authorised as a same-user Unix peer.
    EXPECT_NE(handctl("unix:" + path, "set kr 0.5").find("KR set"), std::string::npos)
        << handctl("unix:" + path, "set kr 0.5");
    EXPECT_EQ(stop(pid, SIGTERM), 0) << slurp(log);
    const std::string text = slurp(log);
    EXPECT_NE(text.find("socket activation: fd 3 (handd-tcp) is " + tcp_ep), std::string::npos)
        << text;
    EXPECT_NE(text.find("socket activation: fd 4 (handd-unix) is unix:" + path), std::string::npos)
        << text;
    EXPECT_NE(text.find("listening on unix:" + path + " (socket passed in)"), std::string::npos)
        << text;
    // Its own defaults (tcp://127.0.0.1:7464, /run/handd) were not bound.
    EXPECT_EQ(text.find("listening on tcp://127.0.0.1:7464"), std::string::npos) << text;
    EXPECT_EQ(text.find("/run/handd"), std::string::npos) << text;
    struct stat st {};
    EXPECT_EQ(stat(path.c_str(), &st), 0) << "the daemon removed a socket it did not make";
    unlink(path.c_str());
}

// SIGTERM during an input recording: exit 0, and the recording replays to the same frames.
TEST(Service, SigtermLeavesAValidRecording) {
    const std::string dir = tempDir();
    const std::string rec = dir + "/run.rec", a = dir + "/a.frames", b = dir + "/b.frames";
    auto daemon = std::make_unique<DaemonProcess>(std::vector<std::string>{
        "--record-input", rec, "--record-frames", a, "--realtime-priority", "0"});
    ASSERT_TRUE(eventually([&] {
        return handctl(daemon->unix(), "status").find("loop    ") != std::string::npos &&
               frames(a).size() >= 500;
    })) << daemon->log();
    const int status = daemon->terminate(SIGTERM);
    ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << daemon->log();
    EXPECT_NE(daemon->log().find("signal 15 (SIGTERM): stopping"), std::string::npos);
    int replay_status = 0;
    const std::string replay_log =
        runCommand(std::string(HANDD_BIN) + " --glove replay:" + rec + " --tracker replay:" + rec +
                       " --duration 120 --realtime-priority 0 --record-frames " + b +
                       " --listen unix:" + dir + "/b.sock 2>&1",
                   replay_status);
    ASSERT_TRUE(WIFEXITED(replay_status) && WEXITSTATUS(replay_status) == 0) << replay_log;
    EXPECT_NE(replay_log.find("replay finished"), std::string::npos) << replay_log;
    const auto recorded = frames(a), replayed = frames(b);
    EXPECT_GE(recorded.size(), 500u);
    ASSERT_EQ(recorded.size(), replayed.size());
    std::size_t differing = 0;
    for (std::size_t i = 0; i < recorded.size(); ++i)
        differing += recorded[i] != replayed[i];
    EXPECT_EQ(differing, 0u);
}

// stderr a pipe whose reader is gone: the status line the main thread prints there, and the
// log lines, meet EPIPE; the daemon must not die of SIGPIPE. (The log writer blocks every
// signal; the main thread's status line is what a SIGPIPE would kill.)
TEST(Service, SigpipeOnAClosedStderrIsIgnored) {
    const std::string dir = tempDir();
    const std::string sock = dir + "/handd.sock";
    int pipe_fds[2];
    ASSERT_EQ(pipe2(pipe_fds, O_CLOEXEC), 0);
    auto args = simArgs();
    args.insert(args.end(), {"--listen", "unix:" + sock, "--status"});
    const pid_t pid = spawn(args, {}, {}, pipe_fds[1]);
    close(pipe_fds[1]);
    ASSERT_TRUE(eventually([&] {
        try {
            handd::client::Client c;
            c.connect("unix:" + sock);
            return true;
        } catch (const std::exception&) {
            return false;
        }
    }));
    close(pipe_fds[0]); // the reader goes; the next log line meets EPIPE
    for (int i = 0; i < 5; ++i) {
        handd::client::Client c; // each connect and disconnect logs a line
        c.connect("unix:" + sock);
    }
    std::this_thread::sleep_for(2500ms); // two status lines, at least, into the broken pipe
    ASSERT_TRUE(alive(pid));
    handd::client::Client c;
    ASSERT_NO_THROW(c.connect("unix:" + sock));
    handd::v1::ServerMessage m;
    EXPECT_TRUE(c.next(m, 5000ms));
    EXPECT_EQ(stop(pid, SIGTERM), 0);
}

namespace {

struct ThreadSched {
    int policy = -1, priority = -1;
};

// The scheduling of the daemon's thread named `name` (policy -1: no such thread).
ThreadSched threadNamed(pid_t pid, const std::string& name) {
    const std::string tasks = "/proc/" + std::to_string(pid) + "/task";
    std::error_code ec;
    for (const auto& entry : std::filesystem::directory_iterator(tasks, ec)) {
        std::string comm = slurp(entry.path().string() + "/comm");
        if (!comm.empty() && comm.back() == '\n')
            comm.pop_back();
        if (comm != name)
            continue;
        const pid_t tid = std::stoi(entry.path().filename().string());
        sched_param param{};
        ThreadSched out;
        out.policy = sched_getscheduler(tid);
        if (sched_getparam(tid, &param) == 0)
            out.priority = param.sched_priority;
        return out;
    }
    return {};
}

} // namespace

// [server] io_realtime_priority reaches the io thread, below the loop's priority; where the
// daemon may not use SCHED_FIFO (no CAP_SYS_NICE) both threads say so and run normally; 0
// leaves the io thread normal whatever the loop gets.
TEST(Service, IoThreadsRunAtTheirRealtimePriorityBelowTheLoop) {
    const std::string dir = tempDir();
    std::ofstream(dir + "/rt.toml") << "[server]\nio_realtime_priority = 7\n";
    std::ofstream(dir + "/off.toml") << "[server]\nio_realtime_priority = 0\n";
    DaemonProcess rt({"--config", dir + "/rt.toml", "--realtime-priority", "15"});
    // The loop thread is named before it sets its own policy: wait for the loop's word on it.
    ASSERT_TRUE(eventually([&] {
        return threadNamed(rt.pid(), "handd-loop").policy >= 0 &&
               threadNamed(rt.pid(), "handd-io0").policy >= 0 &&
               rt.log().find("loop: SCHED_FIFO priority 15") != std::string::npos;
    })) << rt.log();
    const ThreadSched loop = threadNamed(rt.pid(), "handd-loop");
    const ThreadSched io = threadNamed(rt.pid(), "handd-io0");
    if (loop.policy == SCHED_FIFO) {
        EXPECT_EQ(loop.priority, 15);
        EXPECT_EQ(io.policy, SCHED_FIFO);
        EXPECT_EQ(io.priority, 7);
        EXPECT_TRUE(eventually([&] {
            return rt.log().find("io threads: SCHED_FIFO priority 7\n") != std::string::npos;
        })) << rt.log();
    } else {
        EXPECT_EQ(io.policy, SCHED_OTHER);
        EXPECT_TRUE(eventually([&] {
            return rt.log().find("io threads: SCHED_FIFO priority 7 refused") != std::string::npos;
        })) << rt.log();
    }
    DaemonProcess off({"--config", dir + "/off.toml"});
    ASSERT_TRUE(eventually([&] { return threadNamed(off.pid(), "handd-io0").policy >= 0; }))
        << off.log();
    EXPECT_EQ(threadNamed(off.pid(), "handd-io0").policy, SCHED_OTHER);
    EXPECT_EQ(off.log().find("io threads: SCHED_FIFO"), std::string::npos) << off.log();
}
