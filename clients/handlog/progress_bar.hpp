// A one-line progress bar on a terminal stream (redrawn in place with '\r').
#pragma once

#include <cstdint>
#include <ostream>

namespace handd::handlog {

class ProgressBar {
public:
    ProgressBar(std::ostream& out, std::uint64_t total)
        : out_(out)
        , total_(total) {}
    void update(std::uint64_t done);
    void finish();

private:
    std::ostream& out_;
    std::uint64_t total_;
    int last_percent_ = -1;
};

} // namespace handd::handlog
