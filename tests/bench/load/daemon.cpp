// The daemon under test: started per run, sampled through /proc and its status line, killed.
#include "tests/bench/load/daemon.hpp"

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <fcntl.h>
#include <sched.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include "tests/bench/load/stats.hpp"
#include "tests/bench/load/wire.hpp"

namespace handd::load {
namespace {

struct StatusLine {
    double rate = 0, p99 = 0, max = 0;
    unsigned long long missed = 0;
};

// "glove ... | tracker ... | tick 1000.0 Hz p99 12us max 40us missed 0 | ..."
// (daemon/app/status_line.cpp): the devices' parts come first, the loop's starts at "tick ".
bool parseStatus(const std::string& line, StatusLine& s) {
    const auto at = line.find("tick ");
    if (at == std::string::npos)
        return false;
    return std::sscanf(line.c_str() + at, "tick %lf Hz p99 %lfus max %lfus missed %llu", &s.rate,
                       &s.p99, &s.max, &s.missed) == 4;
}

void sleepMs(int ms) {
    ::usleep(static_cast<useconds_t>(ms) * 1000);
}

} // namespace

Daemon::Daemon(DaemonConfig config)
    : config_(std::move(config)) {}

Daemon::~Daemon() {
    stop();
}

void Daemon::start() {
    const std::string tcp = "tcp://127.0.0.1:" + std::to_string(config_.port);
    const std::string unix_ep = "unix:" + config_.unix_path;
    const std::string rate = std::to_string(config_.rate_hz);
    const std::string life = std::to_string(config_.lifetime_s);
    const std::string sim = "sim:" + config_.scenario;
    std::vector<const char*> argv = {config_.path.c_str(), "--listen",  tcp.c_str(),  "--listen",
                                     unix_ep.c_str(),      "--rate",    rate.c_str(), "--glove",
                                     sim.c_str(),          "--tracker", sim.c_str(),  "--status",
                                     "--duration",         life.c_str()};
    if (!config_.scene.empty())
        argv.insert(argv.end(), {"--scene", config_.scene.c_str()});
    const std::string tls = "tls://127.0.0.1:" + std::to_string(config_.tls_port);
    if (config_.tls_port > 0)
        argv.insert(argv.end(), {"--listen", tls.c_str()});
    for (const auto& extra : config_.extra_args)
        argv.push_back(extra.c_str());
    argv.push_back(nullptr);
    pid_ = ::fork();
    if (pid_ < 0)
        throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
    if (pid_ == 0) {
        // If the load tool dies, the daemon must not outlive it.
        ::prctl(PR_SET_PDEATHSIG, SIGKILL);
        if (config_.cpu >= 0) { // before exec: every thread the daemon makes inherits it
            cpu_set_t set;
            CPU_ZERO(&set);
            CPU_SET(config_.cpu, &set);
            ::sched_setaffinity(0, sizeof(set), &set);
        }
        const int log = ::open(config_.log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        const int null = ::open("/dev/null", O_RDWR);
        ::dup2(null, 0);
        ::dup2(null, 1);
        ::dup2(log, 2);
        ::execv(argv[0], const_cast<char* const*>(argv.data()));
        _exit(127);
    }
    Target probe;
    probe.port = config_.port;
    for (int i = 0; i < 250; ++i) { // 5 s at most
        if (!alive())
            throw std::runtime_error("daemon exited at start; see " + config_.log_path);
        const int fd = connectTo(probe);
        if (fd >= 0) {
            ::close(fd);
            return;
        }
        sleepMs(20);
    }
    throw std::runtime_error("daemon did not listen within 5 s");
}

bool Daemon::alive() {
    if (pid_ <= 0)
        return false;
    int st = 0;
    if (::waitpid(pid_, &st, WNOHANG) == pid_) {
        pid_ = -1;
        return false;
    }
    return true;
}

void Daemon::stop() {
    if (pid_ <= 0)
        return;
    ::kill(pid_, SIGTERM);
    for (int i = 0; i < 100; ++i) { // 2 s for a clean stop, then no more patience
        int st = 0;
        if (::waitpid(pid_, &st, WNOHANG) == pid_) {
            pid_ = -1;
            return;
        }
        sleepMs(20);
    }
    ::kill(pid_, SIGKILL);
    ::waitpid(pid_, nullptr, 0);
    pid_ = -1;
}

double Daemon::cpuSeconds() const {
    std::ifstream in("/proc/" + std::to_string(pid_) + "/stat");
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    // comm may hold spaces; fields after its closing ')' are fixed: utime is the 12th, stime 13th.
    const auto close = text.rfind(')');
    if (close == std::string::npos)
        return 0.0;
    std::istringstream rest(text.substr(close + 2));
    std::string field;
    unsigned long long utime = 0, stime = 0;
    for (int i = 3; i <= 15 && rest >> field; ++i) {
        if (i == 14)
            utime = std::stoull(field);
        if (i == 15)
            stime = std::stoull(field);
    }
    return static_cast<double>(utime + stime) / static_cast<double>(::sysconf(_SC_CLK_TCK));
}

void Daemon::memory(long& rss_kib, long& hwm_kib) const {
    rss_kib = hwm_kib = 0;
    std::ifstream in("/proc/" + std::to_string(pid_) + "/status");
    std::string line;
    for (int i = 0; i < 100 && std::getline(in, line); ++i) {
        if (line.rfind("VmRSS:", 0) == 0)
            rss_kib = std::stol(line.substr(6));
        if (line.rfind("VmHWM:", 0) == 0)
            hwm_kib = std::stol(line.substr(6));
    }
}

void Daemon::markWindowStart() {
    std::ifstream in(config_.log_path);
    std::string line;
    StatusLine s;
    for (int i = 0; i < 100000 && std::getline(in, line); ++i)
        if (parseStatus(line, s))
            missed_at_mark_ = s.missed;
    in.clear();
    in.seekg(0, std::ios::end);
    log_mark_ = static_cast<long>(in.tellg());
}

LoopFigures Daemon::loopFigures() const {
    LoopFigures f;
    std::ifstream in(config_.log_path);
    in.seekg(log_mark_);
    std::string line;
    StatusLine s;
    for (int i = 0; i < 100000 && std::getline(in, line); ++i) {
        if (!parseStatus(line, s))
            continue;
        f.measured_rate_hz = f.lines ? std::min(f.measured_rate_hz, s.rate) : s.rate;
        ++f.lines;
        f.jitter_p99_us = std::max(f.jitter_p99_us, s.p99);
        f.jitter_max_us = std::max(f.jitter_max_us, s.max);
        f.missed = s.missed - std::min<std::uint64_t>(s.missed, missed_at_mark_);
    }
    return f;
}

} // namespace handd::load
