// One run's figures, printed as a table and written as JSON.
#pragma once

#include <string>
#include <vector>

#include "tests/bench/load/daemon.hpp"
#include "tests/bench/load/stats.hpp"

namespace handd::load {

struct RunResult {
    std::string transport; // tcp, unix
    std::string mode;      // epoll (one process), fork (a process per client)
    std::string placement; // free (the scheduler's), pinned (daemon on CPU 0, clients elsewhere),
                           // daemon0 (daemon on CPU 0, clients free)
    std::string delivery = "every"; // "every", or "latest" (at most max_rate_hz; 0: every tick)
    double max_rate_hz = 0;
    bool paced = false; // LATEST paced by the clients' FrameRead
    Summary clients;    // the `clients` of the plan (the renderers of a mix)
    Summary loggers;    // EVERY_FRAME loggers beside them; clients == 0: none
    double window_s = 0;
    double cpu_percent = 0;      // the daemon's, of one core
    double load_cpu_percent = 0; // the clients' (this process or its children), of one core
    long rss_kib = 0, hwm_kib = 0;
    LoopFigures loop;
    bool daemon_alive = true;
    std::string error; // the run could not be made
};

struct RunSettings {
    double rate_hz = 0, warmup_s = 0, duration_s = 0;
    std::string contents;
    int cores = 0;
    std::string preset;
    int repeat = 0;
    std::string loadavg_start, loadavg_end; // /proc/loadavg: what else ran on the host
};

void printTable(const std::vector<RunResult>& runs);
// Goals of docs/performance-load.md, checked on the TCP epoll run with 64 clients, the 64
// forked LATEST clients wanting every tick, and the lab mix.
void printGoals(const std::vector<RunResult>& runs);
// p99 of every run of one configuration: the spread the median hides.
void printSpread(const std::vector<RunResult>& reps);
bool writeJson(const std::string& path, const RunSettings& settings,
               const std::vector<RunResult>& runs);

} // namespace handd::load
