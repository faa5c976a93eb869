// Command/reply helpers: every wait is sliced so that a stop request ends it promptly.
#include "drivers/common/command_io.hpp"

#include <cstdio>
#include <string>

namespace handd::drivers {
namespace {

using Clock = std::chrono::steady_clock;
constexpr std::chrono::milliseconds kSlice{20};

std::chrono::milliseconds remaining(Clock::time_point deadline) {
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
    return std::max(std::chrono::milliseconds{0}, std::min(left, kSlice));
}

// One read slice; EOF becomes a DeviceError so that start-up fails like a loss.
std::size_t readSlice(ByteStream& stream, LinkContext& ctx, std::span<std::uint8_t> into,
                      Clock::time_point deadline) {
    ctx.checkStop();
    const std::size_t n = stream.read(std::as_writable_bytes(into),
                                      std::max(remaining(deadline), std::chrono::milliseconds{1}));
    if (n == 0 && stream.eof())
        throw DeviceError("end of stream", "the device closed the connection");
    return n;
}

} // namespace

void sendBytes(ByteStream& stream, std::span<const std::uint8_t> bytes) {
    stream.write(std::as_bytes(bytes));
}

void sendBytes(ByteStream& stream, std::initializer_list<std::uint8_t> bytes) {
    sendBytes(stream, std::span<const std::uint8_t>(bytes.begin(), bytes.size()));
}

void sendText(ByteStream& stream, std::string_view text) {
    stream.write(std::as_bytes(std::span<const char>(text.data(), text.size())));
}

Bytes readExact(ByteStream& stream, LinkContext& ctx, std::size_t n,
                std::chrono::milliseconds timeout, std::string_view what) {
    Bytes out(n);
    std::size_t got = 0;
    const auto deadline = Clock::now() + timeout;
    while (got < n) {
        if (Clock::now() >= deadline)
            throw DeviceError("no reply", "no reply to " + std::string(what) + " within " +
                                              std::to_string(timeout.count()) + " ms (got " +
                                              std::to_string(got) + " of " + std::to_string(n) +
                                              " bytes: " + hexBytes(std::span(out.data(), got)) +
                                              ")");
        got += readSlice(stream, ctx, std::span(out).subspan(got), deadline);
    }
    return out;
}

Bytes readUntil(ByteStream& stream, LinkContext& ctx, std::uint8_t terminator, std::size_t max,
                std::chrono::milliseconds timeout, std::string_view what) {
    Bytes out;
    const auto deadline = Clock::now() + timeout;
    std::uint8_t byte = 0;
    while (out.empty() || out.back() != terminator) {
        if (out.size() >= max)
            throw DeviceError("bad reply", "reply to " + std::string(what) + " longer than " +
                                               std::to_string(max) + " bytes");
        if (Clock::now() >= deadline)
            throw DeviceError("no reply", "no complete reply to " + std::string(what) + " within " +
                                              std::to_string(timeout.count()) + " ms (got " +
                                              std::to_string(out.size()) + " bytes)");
        if (readSlice(stream, ctx, std::span(&byte, 1), deadline) == 1)
            out.push_back(byte);
    }
    return out;
}

std::size_t drainQuiet(ByteStream& stream, LinkContext& ctx, std::chrono::milliseconds quiet,
                       std::chrono::milliseconds limit) {
    std::uint8_t buffer[256];
    std::size_t total = 0;
    const auto end = Clock::now() + limit;
    auto quiet_until = Clock::now() + quiet;
    while (Clock::now() < end && Clock::now() < quiet_until) {
        const std::size_t n = readSlice(stream, ctx, buffer, std::min(end, quiet_until));
        if (n > 0) {
            total += n;
            quiet_until = Clock::now() + quiet;
        }
    }
    return total;
}

std::string hexBytes(std::span<const std::uint8_t> bytes) {
    std::string out;
    char cell[4];
    for (std::uint8_t b : bytes) {
        std::snprintf(cell, sizeof cell, "%02x", b);
        out += (out.empty() ? "" : " ") + std::string(cell);
    }
    return out;
}

} // namespace handd::drivers
