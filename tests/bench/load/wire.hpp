// Client side of the wire for the load tool: connect, Hello, a capped varint reader, frame scan.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace handd::load {

struct Target {
    bool unix_socket = false;
    std::string host = "127.0.0.1";
    std::uint16_t port = 0;
    std::string path;
};

// Blocking connect; -1 and errno on failure.
int connectTo(const Target& target);

// Hello with EVERY_FRAME delivery, varint-delimited, ready to write. `contents` empty: all.
std::string encodeHello(const std::string& name, const std::vector<int>& contents);

// Writes all of `bytes` on a blocking fd; false on error.
bool writeAll(int fd, std::string_view bytes);

// What one ServerMessage told us, from a scan of only the fields the tool needs.
struct Scanned {
    enum Kind { Other, Frame, FramesDropped, Goodbye, Bad } kind = Other;
    std::uint64_t seq = 0;
    std::int64_t tick_monotonic_ns = 0;
    std::uint64_t dropped = 0; // FramesDropped.count
};
Scanned scanServerMessage(std::string_view msg);

// Incremental varint-delimited reader over a byte buffer; refuses messages over the cap so
// a corrupt length cannot make it allocate without bound.
class Reader {
public:
    enum class Status { Message, NeedMore, TooLarge, BadLength };
    explicit Reader(std::size_t cap)
        : cap_(cap) {}

    // Room for up to `n` more bytes; commit(k) after writing k of them.
    char* space(std::size_t n);
    void commit(std::size_t k) { end_ += k; }
    Status next(std::string_view& out);

private:
    std::size_t cap_;
    std::vector<char> buf_;
    std::size_t begin_ = 0, end_ = 0;
};

} // namespace handd::load
