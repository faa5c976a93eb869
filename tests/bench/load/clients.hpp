// The two ways of running N clients: one epoll process, or N forked blocking readers.
#pragma once

#include <string>
#include <vector>

#include "tests/bench/load/stats.hpp"
#include "tests/bench/load/wire.hpp"

namespace handd::load {

struct ClientPlan {
    Target target;
    int clients = 1;
    std::vector<int> contents; // Subscription.contents; empty: everything
    std::size_t max_message_bytes = 1 << 20;
};

// Connects every client (Hello sent), then reads until window.end_ns. `on_window_start` runs
// once when the window opens (the caller samples the daemon there).

// `load_cpu_s`: CPU seconds the client side used inside the window, all threads or children.
std::vector<ClientStats> runEpoll(const ClientPlan& plan, const Window& window,
                                  void (*on_window_start)(void*), void* arg, double& load_cpu_s);

// Forks plan.clients children, each with its own blocking socket; `dir` holds their results.
std::vector<ClientStats> runForked(const ClientPlan& plan, const Window& window,
                                   const std::string& dir, void (*on_window_start)(void*),
                                   void* arg, double& load_cpu_s);

} // namespace handd::load
