// stdout for a 1 kHz stream: lines gather in a buffer written with one write() per batch.
#pragma once

#include <string>

namespace handd::handlog {

// A logger that flushes every line spends more on system calls than on formatting; one
// that never flushes leaves a `jq` downstream waiting. So lines gather here and go out
// when the buffer is large or the caller is about to wait for the socket.
class StdoutBuffer {
public:
    StdoutBuffer() { buffer_.reserve(kFlushBytes + 64 * 1024); }
    ~StdoutBuffer() { flush(); }
    StdoutBuffer(const StdoutBuffer&) = delete;
    StdoutBuffer& operator=(const StdoutBuffer&) = delete;

    // Append a line's text here, then call endLine().
    std::string& text() { return buffer_; }
    void endLine() {
        buffer_ += '\n';
        if (buffer_.size() >= kFlushBytes)
            flush();
    }
    // false once stdout is gone (a closed pipe): the caller stops.
    bool flush();
    bool ok() const { return ok_; }

private:
    static constexpr std::size_t kFlushBytes = 256 * 1024;
    std::string buffer_;
    bool ok_ = true;
};

} // namespace handd::handlog
