// The daemon under test: started per run, sampled through /proc and its status line, killed.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <sys/types.h>

namespace handd::load {

struct DaemonConfig {
    std::string path; // the handd executable
    std::uint16_t port = 0;
    std::uint16_t tls_port = 0; // > 0: also a tls:// listener there (the config has its files)
    std::string unix_path;
    std::string log_path; // its stderr (logs and the --status line)
    double rate_hz = 1000;
    double lifetime_s = 30; // --duration: it stops by itself even if we die
    int cpu = -1;           // >= 0: the daemon and all its threads run on this CPU only
    std::vector<std::string> extra_args; // appended to its command line
    std::string scenario = "demo";       // sim:SCENARIO for both devices
    std::string scene;                   // --scene FILE, unless empty (the scenario's)
};

// Loop figures from the --status lines printed inside the measured window.
struct LoopFigures {
    int lines = 0;            // 0: none seen; the figures below are unknown
    double jitter_p99_us = 0; // worst of the per-second p99s
    double jitter_max_us = 0;
    double measured_rate_hz = 0; // lowest per-second rate
    std::uint64_t missed = 0;    // missed ticks during the window
};

class Daemon {
public:
    explicit Daemon(DaemonConfig config);
    ~Daemon(); // always kills it
    Daemon(const Daemon&) = delete;
    Daemon& operator=(const Daemon&) = delete;

    // Forks and execs, then waits until the TCP port accepts. Throws on failure.
    void start();
    void stop();
    bool alive();
    pid_t pid() const { return pid_; }

    // utime+stime of the daemon, in seconds.
    double cpuSeconds() const;
    // VmRSS and VmHWM, KiB.
    void memory(long& rss_kib, long& hwm_kib) const;
    // Marks the status-log position where the measured window starts.
    void markWindowStart();
    LoopFigures loopFigures() const;

private:
    DaemonConfig config_;
    pid_t pid_ = -1;
    long log_mark_ = 0;
    std::uint64_t missed_at_mark_ = 0;
};

} // namespace handd::load
