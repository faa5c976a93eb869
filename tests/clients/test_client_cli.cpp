// Every client's command line the daemon's way: --version, exit status 2 on a usage error, an
// unknown command named, range checks on numeric flags, and handd-web and handd-dds refusing
// an endpoint that can never parse while they wait for a daemon that is down.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include "tests/integration/daemon_process.hpp"
#ifdef HANDD_DDS_BIN
#include "tests/dds/dds_loopback.hpp"
#endif

namespace {

struct Outcome {
    int status = -1;
    std::string out; // stdout and stderr
};

// A command as a shell runs it, its stdout and stderr together.
Outcome run(const std::string& command) {
    Outcome r;
    int raw = 0;
    r.out = handd::testing::runCommand(command + " 2>&1", raw);
    r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    return r;
}

// "0.1.0": the daemon's version, as `handd --version` prints it.
std::string daemonVersion() {
    const Outcome r = run(HANDD_BIN " --version");
    const std::string prefix = "handd ";
    EXPECT_EQ(r.out.rfind(prefix, 0), 0u) << r.out;
    std::string v = r.out.substr(prefix.size());
    while (!v.empty() && v.back() == '\n')
        v.pop_back();
    return v;
}

struct Client {
    const char* name;
    const char* bin;
};

std::vector<Client> clients() {
    std::vector<Client> out{
        {"handctl", HANDCTL_BIN}, {"handlog", HANDLOG_BIN}, {"handview", HANDVIEW_BIN}};
#ifdef HANDD_WEB_BIN
    out.push_back({"handd-web", HANDD_WEB_BIN});
#endif
#ifdef HANDD_DDS_BIN
    out.push_back({"handd-dds", HANDD_DDS_BIN});
#endif
    return out;
}

// A child with stdout and stderr into `log`, for the clients that keep running.
pid_t startLogged(std::vector<std::string> args, const std::string& log) {
    const pid_t pid = ::fork();
    if (pid == 0) {
        const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
        ::dup2(fd, 1);
        ::dup2(fd, 2);
        handd::testing::execChild(std::move(args));
    }
    return pid;
}

std::string slurp(const std::string& path) {
    std::ifstream in(path);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
}

// Waits until `log` holds `text` or the child has exited; true when it holds it.
bool waitForLine(pid_t pid, const std::string& log, const std::string& text) {
    for (;;) {
        if (slurp(log).find(text) != std::string::npos)
            return true;
        int status = 0;
        if (::waitpid(pid, &status, WNOHANG) == pid)
            return slurp(log).find(text) != std::string::npos;
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
}

class TempDir {
public:
    TempDir() {
        char tmpl[] = "/tmp/handd-cli-XXXXXX";
        if (::mkdtemp(tmpl) == nullptr)
            throw std::runtime_error("mkdtemp");
        path_ = tmpl;
    }
    ~TempDir() { std::filesystem::remove_all(path_); }
    const std::string& path() const { return path_; }

private:
    std::string path_;
};

} // namespace

TEST(ClientCli, EveryClientPrintsTheDaemonsVersion) {
    const std::string version = daemonVersion();
    ASSERT_FALSE(version.empty());
    for (const Client& c : clients()) {
        const Outcome r = run(std::string(c.bin) + " --version");
        EXPECT_EQ(r.status, 0) << c.name << ": " << r.out;
        EXPECT_EQ(r.out, std::string(c.name) + " " + version + "\n") << c.name;
    }
}

// CLI11's own codes (104-109) differ by kind of error; every client exits 2, as handd does.
TEST(ClientCli, UsageErrorsExitTwo) {
    struct Case {
        std::string command, says;
    };
    std::vector<Case> cases{
        {HANDCTL_BIN, "A subcommand is required"},
        {HANDCTL_BIN " status --bogus", "The following argument was not expected: --bogus"},
        {HANDCTL_BIN " calibrate --hand 2", "--hand: expected an integer in [0, 1], got 2"},
        {HANDCTL_BIN " scene load", "FILE is required"},
        {HANDCTL_BIN " scene load x.toml --default-mu abc", "--default-mu"},
        {HANDLOG_BIN " --count abc", "--count: expected a whole number >= 1, got abc"},
        {HANDLOG_BIN " --json --csv", "--json excludes --csv"},
        {HANDLOG_BIN " --bogus", "The following argument was not expected: --bogus"},
        {HANDVIEW_BIN " --after-frames 5", "--after-frames requires --snapshot"},
        {HANDVIEW_BIN " --size 3x3", "--size: width and height between 16 and 8192"},
    };
#ifdef HANDD_WEB_BIN
    cases.push_back({HANDD_WEB_BIN " --bogus", "The following argument was not expected"});
#endif
#ifdef HANDD_DDS_BIN
    cases.push_back({HANDD_DDS_BIN " --bogus", "The following argument was not expected"});
#endif
    for (const Case& c : cases) {
        const Outcome r = run(c.command);
        EXPECT_EQ(r.status, 2) << c.command << ": " << r.out;
        EXPECT_NE(r.out.find(c.says), std::string::npos) << c.command << ": " << r.out;
    }
}

TEST(ClientCli, HandctlNamesAnUnknownCommand) {
    Outcome r = run(HANDCTL_BIN " bogus");
    EXPECT_EQ(r.status, 2) << r.out;
    EXPECT_EQ(r.out.rfind("handctl: unknown command 'bogus' (known: status, scene, set, params, "
                          "reset, calibrate)\n",
                          0),
              0u)
        << r.out;
    r = run(HANDCTL_BIN " --connect unix:/nonexistent.sock scene bogus");
    EXPECT_EQ(r.status, 2) << r.out;
    EXPECT_EQ(r.out.rfind("handctl scene: unknown command 'bogus' (known: load)\n", 0), 0u)
        << r.out;
}

// Values that were taken as "no limit", ignored or used as they came: refused, naming the flag
// and what it takes.
TEST(ClientCli, NumericFlagsAreRangeChecked) {
    struct Case {
        std::string command, says;
    };
    const std::string count = "--count: expected a whole number >= 1, got ";
    const std::string seconds = "expected a number in (0, 1e9], got ";
    const std::string rate = "expected a finite number > 0, got ";
    const std::string elevation =
        "handview: --camera: the elevation in az,el,dist must be in [-90, 90] degrees";
    const std::vector<Case> cases{
        {HANDLOG_BIN " --count 0", count + "0"},
        {HANDLOG_BIN " --count -1", count + "-1"},
        {HANDLOG_BIN " --count 2.5", count + "2.5"},
        {HANDLOG_BIN " --duration 0", "--duration: " + seconds + "0"},
        {HANDLOG_BIN " --duration -1", "--duration: " + seconds + "-1"},
        {HANDLOG_BIN " --duration nan", "--duration: " + seconds + "nan"},
        {HANDLOG_BIN " --duration 1e10", "--duration: " + seconds + "1e10"},
        {HANDLOG_BIN " --rate 0", "--rate: " + rate + "0"},
        {HANDLOG_BIN " --rate -5", "--rate: " + rate + "-5"},
        {HANDLOG_BIN " --rate nan", "--rate: " + rate + "nan"},
        {HANDLOG_BIN " --rate inf", "--rate: " + rate + "inf"},
        {HANDVIEW_BIN " --display-rate 0", "--display-rate: " + rate + "0"},
        {HANDVIEW_BIN " --display-rate -1", "--display-rate: " + rate + "-1"},
        {HANDVIEW_BIN " --display-rate nan", "--display-rate: " + rate + "nan"},
        {HANDVIEW_BIN " --snapshot x.png --timeout -1", "--timeout: " + seconds + "-1"},
        {HANDVIEW_BIN " --snapshot x.png --timeout 0", "--timeout: " + seconds + "0"},
        {HANDVIEW_BIN " --snapshot x.png --timeout nan", "--timeout: " + seconds + "nan"},
        {HANDVIEW_BIN " --camera 0,100,1", elevation},
        {HANDVIEW_BIN " --camera 0,-90.5,1", elevation},
    };
    for (const Case& c : cases) {
        const Outcome r = run(c.command);
        EXPECT_EQ(r.status, 2) << c.command << ": " << r.out;
        EXPECT_NE(r.out.find(c.says), std::string::npos) << c.command << ": " << r.out;
    }
}

TEST(ClientCli, HandviewHelpGivesTheRealDefaultCamera) {
    const Outcome r = run(HANDVIEW_BIN " --help");
    EXPECT_EQ(r.status, 0);
    // camera.hpp's OrbitCamera: azimuth 30, elevation 45, as --snapshot prints it.
    EXPECT_NE(r.out.find("(default 30,45 and a distance"), std::string::npos) << r.out;
    EXPECT_EQ(r.out.find("-60,25"), std::string::npos) << r.out;
}

#ifdef HANDD_WEB_BIN
// An endpoint that can never parse is refused at start; a well-formed one whose daemon is down
// is waited for, serving the page meanwhile.
TEST(ClientCli, WebRefusesAMalformedConnectAndWaitsForADaemonThatIsDown) {
    struct Case {
        std::string args, says;
    };
    const std::vector<Case> cases{
        {"--connect bogus",
         "handd-web: --connect: endpoint 'bogus': want tcp://HOST:PORT, tls://HOST:PORT or "
         "unix:PATH"},
        {"--connect tcp://127.0.0.1:99999", "handd-web: --connect: endpoint "
                                            "'tcp://127.0.0.1:99999': bad port '99999'"},
        {"--connect unix:", "handd-web: --connect: endpoint 'unix:': empty socket path"},
        {"--page-dir /nonexistent-handd-page", "handd-web: --page-dir /nonexistent-handd-page: "
                                               "not a folder"},
        {"--stall-timeout abc", "--stall-timeout: expected an integer in [1, 3600], got abc"},
        {"--stall-timeout 0", "--stall-timeout: expected an integer in [1, 3600], got 0"},
        {"--max-connections 1.5", "--max-connections: expected an integer in [1, 100000]"},
    };
    for (const Case& c : cases) {
        const Outcome r = run(std::string(HANDD_WEB_BIN) + " --listen 127.0.0.1:0 " + c.args);
        EXPECT_EQ(r.status, 2) << c.args << ": " << r.out;
        EXPECT_NE(r.out.find(c.says), std::string::npos) << c.args << ": " << r.out;
    }
    // A port is digits alone (stoi took "17125oops" as 17125), and three.js's folder must be
    // there (without it the page loads blank).
    for (const std::string listen : {"127.0.0.1:17125oops", "127.0.0.1:+17126", "127.0.0.1:-1",
                                     "127.0.0.1:65536", "127.0.0.1: 80"}) {
        const Outcome r = run(std::string(HANDD_WEB_BIN) + " '--listen=" + listen + "'");
        EXPECT_EQ(r.status, 2) << listen << ": " << r.out;
        EXPECT_NE(r.out.find("handd-web: --listen: bad port in " + listen), std::string::npos)
            << listen << ": " << r.out;
    }
    {
        const Outcome r = run(std::string(HANDD_WEB_BIN) +
                              " --listen 127.0.0.1:0 --three-dir /nonexistent-handd-three");
        EXPECT_EQ(r.status, 2) << r.out;
        EXPECT_NE(r.out.find("handd-web: --three-dir /nonexistent-handd-three: not a folder"),
                  std::string::npos)
            << r.out;
    }
    // A file is no page folder either.
    TempDir dir;
    std::ofstream(dir.path() + "/file") << "x";
    Outcome r = run(std::string(HANDD_WEB_BIN) + " --listen 127.0.0.1:0 --page-dir " + dir.path() +
                    "/file");
    EXPECT_EQ(r.status, 2) << r.out;
    EXPECT_NE(r.out.find("--page-dir " + dir.path() + "/file: not a folder"), std::string::npos)
        << r.out;

    const std::string log = dir.path() + "/web.log", sock = dir.path() + "/down.sock";
    pid_t pid = startLogged({HANDD_WEB_BIN, "--listen", "127.0.0.1:0", "--connect", "unix:" + sock,
                             "--page-dir", dir.path()},
                            log);
    ASSERT_GT(pid, 0);
    EXPECT_TRUE(waitForLine(pid, log, "handd down: connect unix:" + sock)) << slurp(log);
    int status = 0;
    EXPECT_EQ(::waitpid(pid, &status, WNOHANG), 0) << "exited: " << slurp(log);
    handd::testing::stopChild(pid, SIGTERM, 10000);
}
#endif

#ifdef HANDD_DDS_BIN
TEST(ClientCli, DdsRefusesAMalformedConnectAndWaitsForADaemonThatIsDown) {
    handd::testing::LoopbackDds dds; // CYCLONEDDS_URI for the children: this machine only
    Outcome r = run(HANDD_DDS_BIN " --connect bogus");
    EXPECT_EQ(r.status, 2) << r.out;
    EXPECT_EQ(r.out, "handd-dds: --connect: endpoint 'bogus': want tcp://HOST:PORT, "
                     "tls://HOST:PORT or unix:PATH\n");
    TempDir dir;
    const std::string config = dir.path() + "/dds.toml";
    std::ofstream(config) << "connect = \"tcp://nohost\"\n";
    r = run(std::string(HANDD_DDS_BIN) + " --config " + config);
    EXPECT_EQ(r.status, 2) << r.out;
    EXPECT_NE(r.out.find("handd-dds: " + config + ": connect: endpoint 'tcp://nohost'"),
              std::string::npos)
        << r.out;

    const std::string log = dir.path() + "/dds.log", sock = dir.path() + "/down.sock";
    pid_t pid = startLogged({HANDD_DDS_BIN, "--config", config, "--connect", "unix:" + sock}, log);
    ASSERT_GT(pid, 0);
    EXPECT_TRUE(waitForLine(pid, log, "; retrying")) << slurp(log);
    int status = 0;
    EXPECT_EQ(::waitpid(pid, &status, WNOHANG), 0) << "exited: " << slurp(log);
    status = handd::testing::stopChild(pid, SIGTERM, 10000);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << slurp(log);
}
#endif
