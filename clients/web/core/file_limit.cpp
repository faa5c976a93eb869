// RLIMIT_NOFILE fitted to --max-connections at start; accept's pause while descriptors are out.
#include "clients/web/core/file_limit.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>

#include <sys/resource.h>

namespace handd::web {

FileLimit fitFileLimit(std::size_t wanted) {
    FileLimit out;
    out.max_connections = wanted;
    rlimit lim{};
    if (getrlimit(RLIMIT_NOFILE, &lim) != 0)
        return out; // nothing known: the accept loop's back-off is all there is
    out.soft = static_cast<std::size_t>(lim.rlim_cur);
    out.hard = static_cast<std::size_t>(lim.rlim_max);
    const auto need = static_cast<rlim_t>(wanted + kBaseDescriptors);
    if (lim.rlim_cur == RLIM_INFINITY || lim.rlim_cur >= need)
        return out;
    const rlim_t target = lim.rlim_max == RLIM_INFINITY ? need : std::min(need, lim.rlim_max);
    if (target > lim.rlim_cur) {
        rlimit raised = lim;
        raised.rlim_cur = target;
        if (setrlimit(RLIMIT_NOFILE, &raised) == 0) {
            lim = raised;
            out.soft = static_cast<std::size_t>(lim.rlim_cur);
            out.raised = true;
        }
    }
    if (lim.rlim_cur >= need)
        return out;
    const auto soft = static_cast<std::size_t>(lim.rlim_cur);
    out.max_connections = soft > kBaseDescriptors ? soft - kBaseDescriptors : 1;
    out.warning =
        "--max-connections " + std::to_string(wanted) + " needs " + std::to_string(need) +
        " descriptors, but RLIMIT_NOFILE allows " + std::to_string(soft) + " (hard limit " +
        (lim.rlim_max == RLIM_INFINITY ? std::string("unlimited") : std::to_string(lim.rlim_max)) +
        "): at most " + std::to_string(out.max_connections) +
        " connections (raise ulimit -Hn or LimitNOFILE=, or lower --max-connections)";
    return out;
}

bool AcceptBackoff::exhausted(int error) {
    return error == EMFILE || error == ENFILE || error == ENOBUFS || error == ENOMEM;
}

std::chrono::milliseconds AcceptBackoff::failed(const std::string& reason, std::size_t open,
                                                std::size_t max_connections, std::string& log) {
    log.clear();
    if (failures_++ == 0) {
        ++spells_;
        since_ = std::chrono::steady_clock::now();
        pause_ = kFirstPause;
        log = "accept failed: " + reason + " with " + std::to_string(open) +
              " connections open (--max-connections " + std::to_string(max_connections) +
              "); accepting paused until descriptors free up";
    } else {
        pause_ = std::min(pause_ * 2, std::chrono::milliseconds(kMaxPause));
    }
    return pause_;
}

std::string AcceptBackoff::succeeded(std::chrono::steady_clock::time_point now) {
    if (failures_ == 0)
        return {};
    const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(now - since_).count();
    char line[160];
    std::snprintf(line, sizeof line, "accepting again after %llu failed accepts over %.1f s",
                  static_cast<unsigned long long>(failures_), static_cast<double>(ms) / 1000.0);
    failures_ = 0;
    pause_ = std::chrono::milliseconds(0);
    return line;
}

} // namespace handd::web
