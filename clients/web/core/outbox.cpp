// Per-connection subscriptions, newest-wins slots and bounded queues.
#include "clients/web/core/outbox.hpp"

#include <algorithm>
#include <cmath>

namespace handd::web {

Outbox::Sub* Outbox::find(std::uint32_t id) {
    for (auto& s : subs_)
        if (s.id == id)
            return &s;
    return nullptr;
}

std::string Outbox::subscribe(const SubscribeItem& item) {
    const auto channel = channelFromId(item.channel_id);
    if (!channel)
        return "no channel " + std::to_string(item.channel_id);
    if (find(item.id) != nullptr)
        return "subscription id " + std::to_string(item.id) + " is in use";
    if (subs_.size() >= limits_.max_subscriptions)
        return "at most " + std::to_string(limits_.max_subscriptions) + " subscriptions";
    Sub s;
    s.id = item.id;
    s.channel = *channel;
    s.acked = item.acked;
    // Rates below 0.01 Hz are taken as 0.01 Hz: a period must fit in 64 bits of ns.
    if (item.max_rate_hz > 0.0)
        s.period_ns = static_cast<std::int64_t>(1e9 / std::max(item.max_rate_hz, 0.01));
    subs_.push_back(std::move(s));
    return {};
}

bool Outbox::unsubscribe(std::uint32_t id) {
    const auto it =
        std::find_if(subs_.begin(), subs_.end(), [&](const Sub& s) { return s.id == id; });
    if (it == subs_.end())
        return false;
    for (const auto& p : it->queue)
        queued_bytes_ -= p->bytes.size();
    subs_.erase(it);
    return true;
}

bool Outbox::ack(std::uint32_t id) {
    Sub* s = find(id);
    if (s == nullptr)
        return false;
    s->in_flight = false;
    return true;
}

bool Outbox::offer(Channel channel, const PayloadPtr& payload, std::int64_t now_ns) {
    if (!isLatest(channel)) {
        // Against the budget once for all of its subscriptions: two of one channel take a large
        // message twice, and the second must not find the first "already waiting".
        const auto takers = static_cast<std::size_t>(std::count_if(
            subs_.begin(), subs_.end(), [&](const Sub& s) { return s.channel == channel; }));
        if (takers > 0 && !fits(takers * payload->bytes.size()))
            return false;
    }
    for (auto& s : subs_) {
        if (s.channel != channel)
            continue;
        if (!isLatest(channel)) {
            s.queue.push_back(payload);
            queued_bytes_ += payload->bytes.size();
            continue;
        }
        // One that was due still waits (the link, or the client's ack, holds it): the newer
        // replaces it, and is due as it was; it would stay older by up to a period otherwise.
        if (s.period_ns > 0 && !s.latest) {
            if (now_ns < s.next_due_ns)
                continue;
            // The next one a period after this one's due time, so the rate holds on average;
            // after a pause at least half a period from now (no burst to catch up).
            s.next_due_ns = std::max(s.next_due_ns + s.period_ns, now_ns + s.period_ns / 2);
        }
        s.latest = payload;
    }
    return true;
}

void Outbox::offerTo(std::uint32_t subscription, const PayloadPtr& payload) {
    if (Sub* s = find(subscription); s != nullptr && isLatest(s->channel))
        s->latest = payload;
}

bool Outbox::fits(std::size_t bytes) const {
    // One message over the budget alone in the queue is one large message (a scene of 16,384
    // objects' SceneChanged is 1.7 MB), not a slow viewer; behind another it is.
    return queued_bytes_ == 0 || queued_bytes_ + bytes <= limits_.max_queued_bytes;
}

bool Outbox::queueText(std::string json) {
    if (!fits(json.size()))
        return false;
    queued_bytes_ += json.size();
    texts_.push_back(std::move(json));
    return true;
}

std::int64_t Outbox::wantedAt(Channel channel) const {
    std::int64_t at = kNever;
    for (const auto& s : subs_) {
        if (s.channel != channel)
            continue;
        // A waiting message is replaced by a newer one (offer()): wanted, to stay the newest.
        if (!isLatest(channel) || s.latest)
            return kNow;
        // Unacked, a message would wait for the ack; the one after the ack is the newest then.
        if (s.acked && s.in_flight)
            continue;
        if (s.period_ns == 0)
            return kNow;
        at = std::min(at, s.next_due_ns);
    }
    return at;
}

std::optional<Outgoing> Outbox::next() {
    if (!texts_.empty()) {
        Outgoing out;
        out.text = true;
        out.json = std::move(texts_.front());
        texts_.pop_front();
        queued_bytes_ -= out.json.size();
        return out;
    }
    for (auto& s : subs_) {
        if (s.queue.empty())
            continue;
        Outgoing out;
        out.subscription = s.id;
        out.payload = std::move(s.queue.front());
        s.queue.pop_front();
        queued_bytes_ -= out.payload->bytes.size();
        return out;
    }
    // Round robin, so that a fast channel does not starve another on a slow link.
    for (std::size_t k = 0; k < subs_.size(); ++k) {
        Sub& s = subs_[(turn_ + k) % subs_.size()];
        if (!s.latest || (s.acked && s.in_flight))
            continue;
        s.in_flight = s.acked;
        turn_ = (turn_ + k + 1) % subs_.size();
        Outgoing out;
        out.subscription = s.id;
        out.payload = std::move(s.latest);
        s.latest.reset();
        return out;
    }
    return std::nullopt;
}

bool Outbox::empty() const {
    if (!texts_.empty())
        return false;
    // A message an ack holds back is not ready: nothing to write for it yet.
    return std::none_of(subs_.begin(), subs_.end(), [](const Sub& s) {
        return (s.latest && !(s.acked && s.in_flight)) || !s.queue.empty();
    });
}

} // namespace handd::web
