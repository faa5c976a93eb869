// What one WebSocket connection is to be sent: its subscriptions, the newest message of each
// LATEST channel, the queue of the others; bounded, and independent of any socket.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "clients/web/core/channels.hpp"

namespace handd::web {

// One channel message, encoded once and shared by every connection that sends it.
struct Payload {
    std::string bytes;
    std::uint64_t timestamp_ns = 0; // the frame's tick (CLOCK_REALTIME), or when it was made
};
using PayloadPtr = std::shared_ptr<const Payload>;

struct Outgoing {
    bool text = false;
    std::string json;               // text: the JSON message
    std::uint32_t subscription = 0; // binary: the Message Data's subscription id
    PayloadPtr payload;
};

class Outbox {
public:
    struct Limits {
        std::size_t max_subscriptions = 16;
        // Text messages and EVERY channels' messages waiting: beyond, the viewer is too slow.
        // A message larger than this is taken into an empty queue all the same.
        std::size_t max_queued_bytes = 1 << 20;
    };
    Outbox() = default;
    explicit Outbox(Limits limits)
        : limits_(limits) {}

    // Empty: accepted. Else why not (unknown channel, id in use, too many).
    std::string subscribe(const SubscribeItem& item);
    // false: no such subscription.
    bool unsubscribe(std::uint32_t id);
    // The client took the last message of an acked subscription; false: no such subscription.
    bool ack(std::uint32_t id);

    // A message of `channel` at `now_ns` (any monotonic clock). A LATEST channel's replaces the
    // one still waiting (newest wins), unless the subscription's maxRateHz says it is not yet
    // due; an EVERY channel's is queued. false: the queue's budget is spent (a message over
    // the whole budget is taken while nothing else waits: it is large, not the viewer slow).
    bool offer(Channel channel, const PayloadPtr& payload, std::int64_t now_ns);
    // The newest message of a latched channel, for a subscription just made to it.
    void offerTo(std::uint32_t subscription, const PayloadPtr& payload);
    bool queueText(std::string json);

    // From when (the clock of offer()) an offer of `channel` would be taken: kNow when one
    // would be at once (a subscription without a rate, one whose due message still waits, an
    // EVERY channel's), a rate's next due time, kNever with no subscription that would take
    // one (none, or an acked one whose message the client has not acked). The source builds a
    // frame's messages only for a channel someone wants (docs/web.md, "Reading handd").
    static constexpr std::int64_t kNow = std::numeric_limits<std::int64_t>::min();
    static constexpr std::int64_t kNever = std::numeric_limits<std::int64_t>::max();
    std::int64_t wantedAt(Channel channel) const;

    // The next message to write: text first, then queued, then the waiting newest ones in turn.
    std::optional<Outgoing> next();
    bool empty() const;
    std::size_t queuedBytes() const { return queued_bytes_; }

private:
    struct Sub {
        std::uint32_t id = 0;
        Channel channel = Channel::Frame;
        std::int64_t period_ns = 0; // 0: every message
        std::int64_t next_due_ns = 0;
        bool acked = false, in_flight = false; // acked: one message until the client's ack
        PayloadPtr latest;                     // LATEST: waiting to be written
        std::deque<PayloadPtr> queue;          // EVERY: in order
    };
    Sub* find(std::uint32_t id);
    bool fits(std::size_t bytes) const;

    Limits limits_;
    std::vector<Sub> subs_;
    std::deque<std::string> texts_;
    std::size_t queued_bytes_ = 0;
    std::size_t turn_ = 0;
};

} // namespace handd::web
