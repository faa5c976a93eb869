// N clients as N forked processes, each a plain blocking reader (as VRPN was measured).
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>

#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include "tests/bench/load/clients.hpp"

namespace handd::load {
namespace {

struct ResultHeader {
    std::uint64_t frames, gaps, dropped, bytes, latencies, newest;
    double cpu_s; // this child's CPU inside the window
    std::int32_t failed;
    char error[124];
};

void child(const ClientPlan& plan, int index, const Window& w, const std::string& file) {
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    ClientStats s;
    double cpu_at_start = -1;
    const int fd = connectTo(plan.target, plan.rcvbufOf(index));
    if (fd < 0 ||
        !writeAll(fd, encodeHello("handd_load_fork", plan.contents, plan.deliveryOf(index)))) {
        s.failed = true;
        s.error = std::string("connect/Hello: ") + std::strerror(errno);
    } else {
        // A receive timeout keeps the loop bounded in time even if the daemon goes quiet.
        const timeval tv{0, 50'000};
        ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof(tv));
        Reader reader(plan.max_message_bytes);
        s.latency_ns.reserve(static_cast<std::size_t>((w.end_ns - w.start_ns) / 1'000'000) + 64);
        for (std::int64_t now = monotonicNs(); now < w.end_ns && !s.failed; now = monotonicNs()) {
            if (cpu_at_start < 0 && now >= w.start_ns)
                cpu_at_start = processCpuSeconds();
            char* space = reader.space(64 * 1024);
            const ssize_t n = ::read(fd, space, 64 * 1024);
            const std::int64_t at = monotonicNs();
            if (n < 0 && (errno == EAGAIN || errno == EINTR))
                continue;
            if (n <= 0) {
                s.failed = true;
                s.error = n == 0 ? "EOF" : std::strerror(errno);
                break;
            }
            reader.commit(static_cast<std::size_t>(n));
            if (at >= w.start_ns && at < w.end_ns)
                s.bytes += static_cast<std::uint64_t>(n);
            std::string_view msg;
            Reader::Status st;
            const std::uint64_t seq_before = s.last_seq;
            while ((st = reader.next(msg)) == Reader::Status::Message && !s.failed)
                s.record(scanServerMessage(msg), at, w);
            s.endRead();
            if (!s.failed && !acknowledgeRead(fd, plan.deliveryOf(index), seq_before, s.last_seq)) {
                s.failed = true;
                s.error = std::string("FrameRead: ") + std::strerror(errno);
            }
            if (st == Reader::Status::TooLarge || st == Reader::Status::BadLength) {
                s.failed = true;
                s.error = "message over the size cap or bad length";
            }
        }
        ::close(fd);
    }
    const double cpu_s = cpu_at_start < 0 ? 0.0 : processCpuSeconds() - cpu_at_start;
    ResultHeader h{s.frames,           s.gaps, s.dropped,        s.bytes, s.latency_ns.size(),
                   s.newest_ns.size(), cpu_s,  s.failed ? 1 : 0, {}};
    std::snprintf(h.error, sizeof(h.error), "%s", s.error.c_str());
    if (FILE* f = std::fopen(file.c_str(), "wb")) {
        std::fwrite(&h, sizeof(h), 1, f);
        std::fwrite(s.latency_ns.data(), sizeof(std::int64_t), s.latency_ns.size(), f);
        std::fwrite(s.newest_ns.data(), sizeof(std::int64_t), s.newest_ns.size(), f);
        std::fclose(f);
    }
}

ClientStats readResult(const std::string& file, double& cpu_s) {
    ClientStats s;
    ResultHeader h{};
    FILE* f = std::fopen(file.c_str(), "rb");
    if (!f || std::fread(&h, sizeof(h), 1, f) != 1 || h.latencies > 100'000'000 ||
        h.newest > h.latencies) {
        s.failed = true;
        s.error = "child left no result";
    } else {
        s.frames = h.frames;
        s.gaps = h.gaps;
        s.dropped = h.dropped;
        s.bytes = h.bytes;
        cpu_s += h.cpu_s;
        s.failed = h.failed != 0;
        h.error[sizeof(h.error) - 1] = 0;
        s.error = h.error;
        s.latency_ns.resize(h.latencies);
        s.newest_ns.resize(h.newest);
        if (std::fread(s.latency_ns.data(), sizeof(std::int64_t), h.latencies, f) != h.latencies ||
            std::fread(s.newest_ns.data(), sizeof(std::int64_t), h.newest, f) != h.newest) {
            s.latency_ns.clear();
            s.newest_ns.clear();
        }
    }
    if (f)
        std::fclose(f);
    std::remove(file.c_str());
    return s;
}

} // namespace

std::vector<ClientStats> runForked(const ClientPlan& plan, const Window& window,
                                   const std::string& dir, void (*on_window_start)(void*),
                                   void* arg, double& load_cpu_s) {
    std::vector<pid_t> pids;
    auto file = [&](int i) { return dir + "/client-" + std::to_string(i) + ".bin"; };
    for (int i = 0; i < plan.total(); ++i) {
        std::fflush(nullptr);
        const pid_t pid = ::fork();
        if (pid == 0) {
            child(plan, i, window, file(i));
            _exit(0); // no destructors: the parent's Daemon object must not kill the daemon
        }
        pids.push_back(pid);
    }
    while (monotonicNs() < window.start_ns)
        ::usleep(1000);
    on_window_start(arg);
    // Children end at end_ns by themselves; 3 s more of grace, then they are killed.
    const std::int64_t deadline = window.end_ns + 3'000'000'000;
    std::size_t left = pids.size();
    while (left > 0 && monotonicNs() < deadline) {
        for (auto& pid : pids)
            if (pid > 0 && ::waitpid(pid, nullptr, WNOHANG) == pid) {
                pid = -1;
                --left;
            }
        ::usleep(10'000);
    }
    for (auto& pid : pids)
        if (pid > 0) {
            ::kill(pid, SIGKILL);
            ::waitpid(pid, nullptr, 0);
        }
    std::vector<ClientStats> out;
    load_cpu_s = 0;
    for (int i = 0; i < plan.total(); ++i)
        out.push_back(readResult(file(i), load_cpu_s));
    return out;
}

} // namespace handd::load
