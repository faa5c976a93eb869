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
    std::string placement; // free (the scheduler's), pinned (daemon on CPU 0, clients elsewhere)
    Summary clients;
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
};

void printTable(const std::vector<RunResult>& runs);
// Goals of docs/performance-load.md, checked on the TCP epoll run with 64 clients.
void printGoals(const std::vector<RunResult>& runs);
bool writeJson(const std::string& path, const RunSettings& settings,
               const std::vector<RunResult>& runs);

} // namespace handd::load
