// The descriptors --max-connections needs against RLIMIT_NOFILE, and the accept loop's back-off
// when they run out all the same.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <string>

namespace handd::web {

// Descriptors the gateway holds besides its connections: stdio, the listener, the io
// context's epoll and eventfd, the signal pipe, handd's two client connections, the page's
// file being read, with margin.
inline constexpr std::size_t kBaseDescriptors = 32;

struct FileLimit {
    std::size_t soft = 0, hard = 0;
    bool raised = false;             // the soft limit was raised towards what was wanted
    std::size_t max_connections = 0; // what the gateway can hold: the wanted, or lowered to fit
    std::string warning;             // non-empty when max_connections was lowered
};

// Raises the soft RLIMIT_NOFILE (up to the hard one) to `wanted` connections and
// kBaseDescriptors; when even the hard limit is lower, max_connections is what fits (at least
// 1) and `warning` says so. handd refuses to start then (daemon/app/file_limit.cpp); the
// gateway's default --max-connections is above a login shell's usual hard limit of 4096, so it
// starts with fewer rather than not at all.
FileLimit fitFileLimit(std::size_t wanted);

// When accept() fails for want of descriptors (EMFILE, ENFILE; ENOBUFS, ENOMEM alike), the
// connection stays in the backlog and the next accept fails at once: accepting again straight away
// spins. The gateway pauses instead, for kFirstPause doubling to kMaxPause, until an accept
// succeeds; the log says a spell's start and its end with its count, once each.
class AcceptBackoff {
public:
    static constexpr std::chrono::milliseconds kFirstPause{20};
    static constexpr std::chrono::milliseconds kMaxPause{500};

    // Whether `error` (an errno) is the descriptors (or the kernel's memory for sockets)
    // running out: a failure the next accept would repeat at once.
    static bool exhausted(int error);
    // A failed accept for want of descriptors: how long to pause. `log` gets the line to
    // print at the spell's first failure, else stays empty.
    std::chrono::milliseconds failed(const std::string& reason, std::size_t open,
                                     std::size_t max_connections, std::string& log);
    // An accept that succeeded: the line that ends a spell (its count and length), or empty.
    std::string succeeded(std::chrono::steady_clock::time_point now);
    bool paused() const { return failures_ > 0; }
    std::uint64_t spells() const { return spells_; }

private:
    std::uint64_t failures_ = 0, spells_ = 0;
    std::chrono::milliseconds pause_{0};
    std::chrono::steady_clock::time_point since_{};
};

} // namespace handd::web
