// The input recording file: header, then typed length-prefixed records (docs/recording.md).
#include "recording/input/input_format.hpp"

#include <bit>
#include <cstring>

namespace handd::recording {
namespace {

// Little-endian byte appends and reads; explicit so the file does not depend on the host.
void putU(std::string& out, std::uint64_t v, int bytes) {
    for (int i = 0; i < bytes; ++i)
        out.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}
void putF64(std::string& out, double v) {
    putU(out, std::bit_cast<std::uint64_t>(v), 8);
}
void putStr(std::string& out, std::string_view s) {
    putU(out, s.size(), 2);
    out.append(s.substr(0, 0xffff));
}

// A cursor over a payload; every read fails (ok = false) past the end.
struct Cursor {
    std::string_view bytes;
    std::size_t pos = 0;
    bool ok = true;

    std::uint64_t u(int n) {
        if (!ok || bytes.size() - pos < static_cast<std::size_t>(n)) {
            ok = false;
            return 0;
        }
        std::uint64_t v = 0;
        for (int i = 0; i < n; ++i)
            v |= std::uint64_t{static_cast<unsigned char>(bytes[pos + i])} << (8 * i);
        pos += static_cast<std::size_t>(n);
        return v;
    }
    double f64() { return std::bit_cast<double>(u(8)); }
    std::int64_t i64() { return static_cast<std::int64_t>(u(8)); }
    std::string str() {
        const auto n = static_cast<std::size_t>(u(2));
        if (!ok || bytes.size() - pos < n) {
            ok = false;
            return {};
        }
        std::string s(bytes.substr(pos, n));
        pos += n;
        return s;
    }
};

} // namespace

std::string encodeHeader(const InputRecordingHeader& header) {
    std::string block;
    putStr(block, header.glove_spec);
    putStr(block, header.glove_layout);
    putU(block, header.channel_count, 2);
    putStr(block, header.tracker_spec);
    putF64(block, header.tick_rate_hz);
    putStr(block, header.scene_source);
    // Appended, so that the fields of version 1 keep their places.
    if (!header.more_hands.empty()) {
        putU(block, header.more_hands.size(), 1);
        for (const RecordedHandDevices& h : header.more_hands) {
            putStr(block, h.glove_spec);
            putStr(block, h.glove_layout);
            putU(block, h.channel_count, 2);
            putStr(block, h.tracker_spec);
        }
    }

    std::string out(kInputRecordingMagic);
    putU(out, header.more_hands.empty() ? kInputRecordingVersion : kInputRecordingVersionHands, 2);
    // The header block is length-prefixed too, so later versions may append fields.
    putU(out, block.size(), 4);
    out += block;
    return out;
}

std::string encodeRecord(RecordType type, std::string_view payload) {
    std::string out;
    out.reserve(5 + payload.size());
    appendRecord(type, payload, out);
    return out;
}

void appendRecord(RecordType type, std::string_view payload, std::string& out) {
    putU(out, static_cast<std::uint8_t>(type), 1);
    putU(out, payload.size(), 4);
    out.append(payload);
}

std::string encodeGlove(const GloveSample& sample) {
    std::string out;
    putU(out, sample.seq, 8);
    putU(out, static_cast<std::uint64_t>(sample.device_time_ns), 8);
    const int count = std::min(std::max(sample.channel_count, 0), kMaxGloveChannels);
    putU(out, static_cast<std::uint64_t>(count), 2);
    for (int i = 0; i < count; ++i)
        putF64(out, sample.channels[static_cast<std::size_t>(i)]);
    return out;
}

std::string encodeTracker(const TrackerSample& sample) {
    std::string out;
    putU(out, sample.seq, 8);
    putU(out, static_cast<std::uint64_t>(sample.device_time_ns), 8);
    for (double v : sample.position)
        putF64(out, v);
    for (double v : sample.orientation)
        putF64(out, v);
    return out;
}

std::string encodeTick(const TickRecord& tick) {
    std::string out;
    putU(out, tick.tick, 8);
    putF64(out, tick.time_s);
    putU(out, static_cast<std::uint64_t>(tick.tick_monotonic_ns), 8);
    putU(out, tick.glove_seq, 8);
    putU(out, tick.tracker_seq, 8);
    if (tick.hands > 1) {
        putU(out, tick.glove_seq_1, 8);
        putU(out, tick.tracker_seq_1, 8);
    }
    return out;
}

std::string encodeOfHand(int hand, std::string_view payload) {
    std::string out;
    out.reserve(1 + payload.size());
    putU(out, static_cast<std::uint64_t>(hand), 1);
    out.append(payload);
    return out;
}

bool decodeOfHand(std::string_view payload, int& hand, std::string_view& rest) {
    if (payload.empty())
        return false;
    hand = static_cast<unsigned char>(payload[0]);
    if (hand < 1 || hand >= kMaxRecordedHands)
        return false;
    rest = payload.substr(1);
    return true;
}

bool decodeGlove(std::string_view payload, GloveSample& out) {
    Cursor c{payload};
    out.seq = c.u(8);
    out.device_time_ns = c.i64();
    const auto count = static_cast<int>(c.u(2));
    if (!c.ok || count > kMaxGloveChannels)
        return false;
    out.channel_count = count;
    out.channels.fill(0.0);
    for (int i = 0; i < count; ++i)
        out.channels[static_cast<std::size_t>(i)] = c.f64();
    return c.ok;
}

bool decodeTracker(std::string_view payload, TrackerSample& out) {
    Cursor c{payload};
    out.seq = c.u(8);
    out.device_time_ns = c.i64();
    for (double& v : out.position)
        v = c.f64();
    for (double& v : out.orientation)
        v = c.f64();
    return c.ok;
}

bool decodeTick(std::string_view payload, TickRecord& out) {
    Cursor c{payload};
    out.tick = c.u(8);
    out.time_s = c.f64();
    out.tick_monotonic_ns = c.i64();
    out.glove_seq = c.u(8);
    out.tracker_seq = c.u(8);
    out.hands = 1;
    out.glove_seq_1 = out.tracker_seq_1 = 0;
    if (c.ok && c.pos < payload.size()) {
        out.glove_seq_1 = c.u(8);
        out.tracker_seq_1 = c.u(8);
        out.hands = 2;
    }
    return c.ok && c.pos == payload.size();
}

std::string describeTruncation(const Truncation& t) {
    if (!t.size_known)
        return "the last record, at byte " + std::to_string(t.offset) + ", has " +
               std::to_string(t.have) + " bytes of its 5-byte head (at least " +
               std::to_string(t.missing) + " cut)";
    return "the last record, at byte " + std::to_string(t.offset) + ", has " +
           std::to_string(t.have) + " of its " + std::to_string(t.have + t.missing) + " bytes (" +
           std::to_string(t.missing) + " cut)";
}

// Shared with the reader: the header block's fields.
bool decodeHeaderBlock(std::string_view block, InputRecordingHeader& out) {
    Cursor c{block};
    out.glove_spec = c.str();
    out.glove_layout = c.str();
    out.channel_count = static_cast<std::uint16_t>(c.u(2));
    out.tracker_spec = c.str();
    out.tick_rate_hz = c.f64();
    out.scene_source = c.str();
    out.more_hands.clear();
    if (c.ok && c.pos < block.size()) {
        const auto n = static_cast<int>(c.u(1));
        if (n < 1 || n >= kMaxRecordedHands)
            return false;
        for (int h = 0; h < n && c.ok; ++h) {
            RecordedHandDevices d;
            d.glove_spec = c.str();
            d.glove_layout = c.str();
            d.channel_count = static_cast<std::uint16_t>(c.u(2));
            d.tracker_spec = c.str();
            out.more_hands.push_back(std::move(d));
        }
    }
    return c.ok;
}

} // namespace handd::recording
