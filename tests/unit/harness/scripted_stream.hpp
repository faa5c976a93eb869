// A byte stream peer for link tests: what it is sent, passed to a reply rule; what it answers, read
// back.
#pragma once

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <deque>
#include <thread>

#include "drivers/api/byte_stream.hpp"
#include "drivers/common/command_io.hpp"

namespace handd::testing {

// Each write is handed to onWrite() whole; answer() queues bytes that reads then return at
// once. A read with nothing queued sleeps at most `idle` (not its whole timeout), as a quiet
// line would: the link under test gets to run its timers.
class ScriptedStream : public drivers::ByteStream {
public:
    explicit ScriptedStream(std::chrono::milliseconds idle)
        : idle_(idle) {}

    std::size_t read(std::span<std::byte> buffer, std::chrono::milliseconds timeout) override {
        if (pending_.empty()) {
            std::this_thread::sleep_for(std::min(timeout, idle_));
            return 0;
        }
        std::size_t n = 0;
        while (n < buffer.size() && !pending_.empty()) {
            buffer[n++] = std::byte{pending_.front()};
            pending_.pop_front();
        }
        return n;
    }
    void write(std::span<const std::byte> data) override {
        drivers::Bytes b;
        for (std::byte x : data)
            b.push_back(std::to_integer<std::uint8_t>(x));
        onWrite(b);
    }
    bool eof() const override { return false; }
    void close() override {}

protected:
    virtual void onWrite(const drivers::Bytes& written) = 0;
    void answer(const drivers::Bytes& b) { pending_.insert(pending_.end(), b.begin(), b.end()); }

private:
    std::chrono::milliseconds idle_;
    std::deque<std::uint8_t> pending_;
};

} // namespace handd::testing
