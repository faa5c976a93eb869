// handd-web's refusals and drops, counted by reason and logged without flooding the log.
#pragma once

#include <cstdint>
#include <cstdio>
#include <map>
#include <string>

namespace handd::web {

// Counted reasons, logged the first few times and then every 1000th (a hostile client must not
// flood the log).
class Counters {
public:
    void count(const std::string& what, const std::string& detail = {}) {
        const std::uint64_t n = ++counts_[what];
        if (n <= 5 || n % 1000 == 0)
            std::fprintf(stderr, "handd-web: %s%s%s (%llu so far)\n", what.c_str(),
                         detail.empty() ? "" : ": ", detail.c_str(),
                         static_cast<unsigned long long>(n));
    }

private:
    std::map<std::string, std::uint64_t> counts_; // one thread's (the io thread's)
};

} // namespace handd::web
