// A one-line progress bar.
#include "clients/handlog/progress_bar.hpp"

#include <string>

namespace handd::handlog {

void ProgressBar::update(std::uint64_t done) {
    const int percent = total_ == 0 ? 100 : static_cast<int>(done * 100 / total_);
    if (percent == last_percent_)
        return; // redraw only when it changes
    last_percent_ = percent;
    constexpr int kWidth = 40;
    const int filled = percent * kWidth / 100;
    out_ << '\r' << '[' << std::string(filled, '#') << std::string(kWidth - filled, ' ') << "] "
         << percent << '%' << std::flush;
    line_open_ = true;
}

void ProgressBar::finish() {
    update(total_);
    out_ << '\n';
    line_open_ = false;
}

ProgressBar::~ProgressBar() {
    if (line_open_)
        out_ << '\n' << std::flush;
}

} // namespace handd::handlog
