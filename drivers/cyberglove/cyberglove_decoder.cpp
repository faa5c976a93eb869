// CyberGlove framing: fixed-length records checked byte by byte, error tails, resync on garbage.
#include "drivers/cyberglove/cyberglove_decoder.hpp"

#include <algorithm>

namespace handd::drivers::cyberglove {
namespace {

bool isHeader(std::uint8_t b) {
    return b == 'S' || b == 'G';
}

} // namespace

Decoder::Decoder(DecoderConfig config)
    : config_(config)
    , payload_(static_cast<std::size_t>(std::clamp(config.sensors, 1, kMaxSensors)) +
               (config.timestamp ? kTimestampBytes : 0) + (config.status ? 1 : 0))
    , buffer_(4 * (payload_ + 2) + 16) {
    config_.sensors = std::clamp(config.sensors, 1, kMaxSensors);
}

// "e s", "es", "e g", "eg" (one or two of them), then the terminator.
Decoder::Tail Decoder::errorTail(std::span<const std::uint8_t> d, std::size_t pos) const {
    Tail tail;
    for (int pairs = 0; pairs < 2; ++pairs) {
        if (pos >= d.size())
            return {Tail::State::Need};
        if (d[pos] != 'e')
            break;
        ++pos;
        if (pos < d.size() && d[pos] == ' ')
            ++pos;
        if (pos >= d.size())
            return {Tail::State::Need};
        if (d[pos] == 's')
            tail.sample_error = true;
        else if (d[pos] == 'g')
            tail.unplugged = true;
        else
            return {Tail::State::Bad};
        ++pos;
    }
    if (pos >= d.size())
        return {Tail::State::Need};
    if (d[pos] != 0 || !(tail.sample_error || tail.unplugged))
        return {Tail::State::Bad};
    tail.state = Tail::State::Ok;
    tail.end = pos + 1;
    return tail;
}

Record Decoder::record(std::span<const std::uint8_t> d) const {
    Record r;
    r.header = d[0];
    r.count = config_.sensors;
    std::copy_n(d.begin() + 1, r.count, r.sensors.begin());
    std::size_t pos = 1 + static_cast<std::size_t>(r.count);
    if (config_.timestamp) {
        std::uint64_t stamp = 0;
        for (std::size_t i = 0; i < kTimestampBytes; ++i)
            stamp = (stamp << 8) | d[pos + i];
        r.stamp = stamp;
        pos += kTimestampBytes;
    }
    if (config_.status)
        r.status = d[pos];
    return r;
}

std::optional<Event> Decoder::next() {
    for (;;) {
        const auto d = buffer_.data();
        if (d.empty())
            return std::nullopt;
        if (!isHeader(d[0])) {
            buffer_.discard(1);
            continue;
        }
        // The short error reply: header then the error tail, no payload.
        if (d.size() < 2)
            return std::nullopt;
        if (d[1] == 'e') {
            const Tail tail = errorTail(d, 1);
            if (tail.state == Tail::State::Need)
                return std::nullopt;
            if (tail.state == Tail::State::Ok) {
                buffer_.consume(tail.end);
                return Event{Event::Kind::Error, {}, tail.sample_error, tail.unplugged};
            }
        }
        const std::size_t sensors_end =
            std::min(d.size(), 1 + static_cast<std::size_t>(config_.sensors));
        if (std::any_of(d.begin() + 1, d.begin() + static_cast<std::ptrdiff_t>(sensors_end),
                        [](std::uint8_t b) { return b == 0 || b == 0xFF; })) {
            buffer_.discard(1); // 0 and 255 are never sensor bytes
            continue;
        }
        const std::size_t end = 1 + payload_;
        if (d.size() <= end)
            return std::nullopt;
        if (d[end] == 0) {
            Event event{Event::Kind::Record, record(d)};
            buffer_.consume(end + 1);
            return event;
        }
        const Tail tail = errorTail(d, end);
        if (tail.state == Tail::State::Need)
            return std::nullopt;
        if (tail.state == Tail::State::Ok) {
            // The reading came with an error: its values are not to be trusted.
            buffer_.consume(tail.end);
            return Event{Event::Kind::Error, {}, tail.sample_error, tail.unplugged};
        }
        buffer_.discard(1);
    }
}

} // namespace handd::drivers::cyberglove
