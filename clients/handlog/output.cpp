// Batched writes of handlog's lines to file descriptor 1.
#include "clients/handlog/output.hpp"

#include <cerrno>

#include <unistd.h>

namespace handd::handlog {

bool StdoutBuffer::flush() {
    std::size_t done = 0;
    while (ok_ && done < buffer_.size()) {
        const ssize_t n = ::write(1, buffer_.data() + done, buffer_.size() - done);
        if (n < 0 && errno == EINTR)
            continue;
        if (n <= 0)
            ok_ = false;
        else
            done += static_cast<std::size_t>(n);
    }
    buffer_.clear();
    return ok_;
}

} // namespace handd::handlog
