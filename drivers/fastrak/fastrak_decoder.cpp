// Fastrak framing: header check, then item by item with plausibility, resync on failure.
#include "drivers/fastrak/fastrak_decoder.hpp"

#include <charconv>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

#include "drivers/fastrak/fastrak_protocol.hpp"

namespace handd::drivers::fastrak {
namespace {

// Beyond this the bytes were not a record: the Fastrak's reach is a few metres.
constexpr double kMaxInches = 400.0;

bool isStatus(std::uint8_t b) {
    return b == ' ' || (b >= 'A' && b <= 'Z') || (b >= 'a' && b <= 'z');
}

float littleFloat(const std::uint8_t* p) {
    const std::uint32_t bits = std::uint32_t{p[0]} | (std::uint32_t{p[1]} << 8) |
                               (std::uint32_t{p[2]} << 16) | (std::uint32_t{p[3]} << 24);
    float f = 0.0f;
    std::memcpy(&f, &bits, sizeof f);
    return f;
}

} // namespace

Decoder::Decoder(DecoderConfig config)
    : config_(std::move(config))
    , size_(recordBytes(config_.items, config_.binary))
    , buffer_(4 * size_ + 16) {
    for (int item : config_.items)
        if (!itemBytes(item, config_.binary))
            throw std::invalid_argument("Fastrak output item " + std::to_string(item) +
                                        " is not decoded");
}

// One number: a little-endian float32, or a 7-character ASCII field.
bool Decoder::field(std::span<const std::uint8_t> d, std::size_t& pos, double& out) const {
    if (config_.binary) {
        out = littleFloat(d.data() + pos);
        pos += 4;
        return std::isfinite(out);
    }
    const char* begin = reinterpret_cast<const char*>(d.data() + pos);
    const char* end = begin + kAsciiFieldChars;
    pos += kAsciiFieldChars;
    while (begin < end && *begin == ' ')
        ++begin;
    if (begin < end && *begin == '+')
        ++begin;
    const auto [ptr, ec] = std::from_chars(begin, end, out);
    return ec == std::errc() && ptr == end && std::isfinite(out);
}

std::optional<Record> Decoder::decode(std::span<const std::uint8_t> d) const {
    Record r;
    r.station = d[1] - '0';
    r.status = d[2];
    const double to_m = config_.centimetres ? 0.01 : kMetresPerInch;
    const double max_units = config_.centimetres ? kMaxInches * 2.54 : kMaxInches;
    std::size_t pos = kHeaderBytes;
    for (int item : config_.items) {
        if (item == kItemSpace) {
            if (d[pos++] != ' ')
                return std::nullopt;
        } else if (item == kItemCrLf) {
            if (d[pos] != '\r' || d[pos + 1] != '\n')
                return std::nullopt;
            pos += 2;
        } else if (item == kItemPosition) {
            for (double& c : r.position_m) {
                if (!field(d, pos, c) || std::abs(c) > max_units)
                    return std::nullopt;
                c *= to_m;
            }
            r.has_position = true;
        } else if (item == kItemEuler) {
            std::array<double, 3> a{};
            for (double& c : a)
                if (!field(d, pos, c) || std::abs(c) > 360.0)
                    return std::nullopt;
            r.orientation = quatFromZyxDegrees(a[0], a[1], a[2]);
            normaliseQuat(r.orientation);
            r.has_orientation = true;
        } else if (item == kItemQuaternion) {
            for (double& c : r.orientation)
                if (!field(d, pos, c))
                    return std::nullopt;
            if (!normaliseQuat(r.orientation))
                return std::nullopt;
            r.has_orientation = true;
        }
    }
    return r;
}

std::optional<Record> Decoder::next() {
    for (;;) {
        const auto d = buffer_.data();
        if (d.empty())
            return std::nullopt;
        const bool header_ok = d[0] == '0' && (d.size() < 2 || (d[1] >= '1' && d[1] <= '4')) &&
                               (d.size() < 3 || isStatus(d[2]));
        if (!header_ok) {
            buffer_.discard(1);
            continue;
        }
        if (d.size() < size_)
            return std::nullopt;
        if (auto record = decode(d)) {
            buffer_.consume(size_);
            return record;
        }
        buffer_.discard(1);
    }
}

} // namespace handd::drivers::fastrak
