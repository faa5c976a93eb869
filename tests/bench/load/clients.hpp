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
    Delivery delivery;         // of the `clients`
    int loggers = 0;           // EVERY_FRAME clients beside them (the lab mix's loggers)
    int latest_rcvbuf = 0;     // SO_RCVBUF of LATEST clients over TCP; 0: the kernel's
    std::vector<int> contents; // Subscription.contents; empty: everything
    std::size_t max_message_bytes = 1 << 20;

    int total() const { return clients + loggers; }
    bool isLogger(int i) const { return i >= clients; }
    Delivery deliveryOf(int i) const { return isLogger(i) ? Delivery{} : delivery; }
    int rcvbufOf(int i) const { return deliveryOf(i).every_frame ? 0 : latest_rcvbuf; }
};

// Connects every client (Hello sent), then reads until window.end_ns. The result has
// plan.total() entries, the loggers last. `on_window_start` runs
// once when the window opens (the caller samples the daemon there).

// `load_cpu_s`: CPU seconds the client side used inside the window, all threads or children.
std::vector<ClientStats> runEpoll(const ClientPlan& plan, const Window& window,
                                  void (*on_window_start)(void*), void* arg, double& load_cpu_s);

// Forks plan.clients children, each with its own blocking socket; `dir` holds their results.
std::vector<ClientStats> runForked(const ClientPlan& plan, const Window& window,
                                   const std::string& dir, void (*on_window_start)(void*),
                                   void* arg, double& load_cpu_s);

} // namespace handd::load
