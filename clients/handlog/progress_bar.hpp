// A one-line progress bar on a terminal stream (redrawn in place with '\r'). Its line is
// ended by finish() or, when the work stopped before (an error, an exception), by the
// destructor: what is said next starts on a line of its own.
#pragma once

#include <cstdint>
#include <ostream>

namespace handd::handlog {

class ProgressBar {
public:
    ProgressBar(std::ostream& out, std::uint64_t total)
        : out_(out)
        , total_(total) {}
    ~ProgressBar();
    ProgressBar(const ProgressBar&) = delete;
    ProgressBar& operator=(const ProgressBar&) = delete;
    void update(std::uint64_t done);
    void finish(); // 100%, and the line ended

private:
    std::ostream& out_;
    std::uint64_t total_;
    int last_percent_ = -1;  // -1: nothing drawn
    bool line_open_ = false; // drawn, and its line not ended
};

} // namespace handd::handlog
