// Client side of the wire for the load tool: connect, Hello, and a scan of frames for timing.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "wire/framing.hpp"

namespace handd::load {

struct Target {
    bool unix_socket = false;
    std::string host = "127.0.0.1";
    std::uint16_t port = 0;
    std::string path;
    bool tls = false; // TCP to the daemon's tls:// listener (epoll clients only)
};

// Blocking connect; -1 and errno on failure. `rcvbuf` > 0: SO_RCVBUF, set before connecting
// (TCP only), as clients/lib does for LATEST subscriptions.
int connectTo(const Target& target, int rcvbuf = 0);

// What a client asks for: EVERY_FRAME, or LATEST at most `max_rate_hz` (0: every tick),
// paced (LATEST only: a FrameRead after each read that held a frame, as clients/lib does).
struct Delivery {
    bool every_frame = true;
    double max_rate_hz = 0;
    bool paced = false;
};

// Hello, varint-delimited, ready to write. `contents` empty: all.
std::string encodeHello(const std::string& name, const std::vector<int>& contents,
                        const Delivery& delivery);

// FrameRead{seq}, varint-delimited: the client has read up to `seq`.
std::string encodeFrameRead(std::uint64_t seq);

// After a read: a paced client says FrameRead for the newest frame it read, `last_seq`
// (ClientStats::last_seq), if the read held one (last_seq moved from `seq_before`). False
// when the write failed.
bool acknowledgeRead(int fd, const Delivery& delivery, std::uint64_t seq_before,
                     std::uint64_t last_seq);

// Writes all of `bytes` on a blocking fd; false on error.
bool writeAll(int fd, std::string_view bytes);

// What one ServerMessage told us, from a scan of only the fields the tool needs.
struct Scanned {
    enum Kind { Other, Frame, FramesDropped, Goodbye, Bad } kind = Other;
    std::uint64_t seq = 0;
    std::int64_t tick_monotonic_ns = 0;
    std::uint64_t dropped = 0; // FramesDropped.count
    std::size_t bytes = 0;     // the ServerMessage's, without its length prefix
};
Scanned scanServerMessage(std::string_view msg);

// The varint-delimited reader is handd_wire's own.
using Reader = wire::DelimitedReader;

} // namespace handd::load
