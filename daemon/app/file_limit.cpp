// The descriptors max_clients needs against RLIMIT_NOFILE, checked (and raised) at start.
#include "daemon/app/file_limit.hpp"

#include <cerrno>
#include <cstring>

#include <sys/resource.h>

#include "config/config_error.hpp"
#include "daemon/server/admission.hpp"

namespace handd::app {

FileLimit ensureFileLimit(std::size_t max_clients, const std::string& origin) {
    rlimit lim{};
    if (getrlimit(RLIMIT_NOFILE, &lim) != 0)
        throw config::ConfigError(std::string("RLIMIT_NOFILE: ") + std::strerror(errno));
    // The refusals being told are outside max_clients; without them a connect flood would
    // take the descriptors the base keeps for reloads, recordings and devices.
    const auto need = static_cast<rlim_t>(max_clients + server::kMaxRefusing + kBaseDescriptors);
    FileLimit out{static_cast<std::size_t>(lim.rlim_cur), static_cast<std::size_t>(lim.rlim_max)};
    if (lim.rlim_cur != RLIM_INFINITY && lim.rlim_cur >= need)
        return out;
    if (lim.rlim_cur == RLIM_INFINITY)
        return out;
    if (lim.rlim_max != RLIM_INFINITY && lim.rlim_max < need)
        throw config::ConfigError(
            origin + ": " + std::to_string(max_clients) + " clients need " + std::to_string(need) +
            " descriptors, but the hard RLIMIT_NOFILE is " + std::to_string(lim.rlim_max) +
            ": lower max_clients or raise the limit (ulimit -Hn, LimitNOFILE=)");
    lim.rlim_cur = lim.rlim_max == RLIM_INFINITY ? need : lim.rlim_max;
    if (setrlimit(RLIMIT_NOFILE, &lim) != 0)
        throw config::ConfigError(origin + ": cannot raise RLIMIT_NOFILE to " +
                                  std::to_string(lim.rlim_cur) + ": " + std::strerror(errno));
    out.soft = static_cast<std::size_t>(lim.rlim_cur);
    out.raised = true;
    return out;
}

} // namespace handd::app
