// Messages one WebSocket has written and its peer's TCP has not yet acknowledged, and whether
// the next may go (pure: the socket's counts are given).
#pragma once

#include <array>
#include <cstdint>

#include "pacing/queue_watch.hpp"

namespace handd::web {

// A message is on its way from its write until TCP has acknowledged its last byte. The next
// is written only while fewer than the window are on their way, so what waits in the outbox,
// the newest, is what goes next. The window is up to 64 messages (a far link that drains fast
// keeps its rate: 64 per round trip; on loopback a peer that delays its ack 40 ms keeps 1 kHz),
// climbed to from one, a message more per round trip that shows no queue (had the first
// messages queued at once, a standing queue would be all the watch ever saw), and no more
// than the queue watch finds the link carries without a queue (one, over a slow link), from
// the messages' own loop times.
class SendPace {
public:
    static constexpr std::uint32_t kMaxOnTheirWay = 64;

    // The socket's stream offsets: `acked` bytes TCP has acknowledged, in all, the last ack
    // at `acked_at_ns`. Messages wholly acknowledged are counted off (their loop times to the
    // queue watch). True when the next message may be written.
    bool mayWrite(std::uint64_t acked, std::int64_t acked_at_ns);
    // A message was written at `at_ns`, and the socket's stream now ends at `end` (bytes
    // acknowledged and bytes the kernel still holds).
    void wrote(std::uint64_t end, std::int64_t at_ns);
    std::uint32_t onTheirWay() const { return count_; }
    std::uint32_t window() const {
        return watch_.limit() < kMaxOnTheirWay ? watch_.limit() : kMaxOnTheirWay;
    }
    const pacing::QueueWatch& queueWatch() const { return watch_; }

private:
    struct Sent {
        std::uint64_t end = 0;
        std::int64_t at_ns = 0;
        std::uint32_t ahead = 0, window = 1;
    };
    std::array<Sent, kMaxOnTheirWay> sent_{};
    std::uint32_t count_ = 0;
    pacing::QueueWatch watch_{1}; // from one: a standing queue would hide the base
};

// The socket `fd` under `pace`: whether the next message may go, messages TCP acknowledged
// (TCP_INFO's tcpi_bytes_acked) counted off first. A socket that says nothing of its acks
// (not TCP, an old kernel) is not held. The last ack's time is the kernel's (tcpi_last_ack_recv).
bool roomOn(SendPace& pace, int fd, std::int64_t now_ns);
// The message written at `at_ns` is wholly in the kernel: the stream ends at what TCP has
// acknowledged and what the kernel still holds (SIOCOUTQ).
void wroteOn(SendPace& pace, int fd, std::int64_t at_ns);

} // namespace handd::web
