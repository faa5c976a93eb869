// Data Glove 5 framing: length from header spacing, learnt checksum, confirmation after a loss.
#include "drivers/fivedt/dg5_decoder.hpp"

#include <numeric>

namespace handd::drivers::fivedt {
namespace {

constexpr int kLengthConfirmations = 3;
constexpr int kChecksumRecords = 8;

} // namespace

Dg5Decoder::Dg5Decoder()
    : buffer_(64) {}

void Dg5Decoder::lose(std::size_t n) {
    buffer_.discard(n);
    confirm_next_ = true;
}

// While the length is unknown: 9 if a header follows 9 bytes on, 10 if one follows 10.
std::optional<std::size_t> Dg5Decoder::learnLength(std::span<const std::uint8_t> d) {
    std::size_t found = 0;
    if (d.size() >= 10 && d[9] == kDg5Header)
        found = 9;
    else if (d.size() >= 11 && d[10] == kDg5Header)
        found = 10;
    else
        return std::nullopt;
    confirmations_ = found == candidate_ ? confirmations_ + 1 : 1;
    candidate_ = found;
    if (confirmations_ >= kLengthConfirmations)
        length_ = found;
    return found;
}

bool Dg5Decoder::checksumOk(std::span<const std::uint8_t> d) {
    const auto data_sum =
        static_cast<std::uint8_t>(std::accumulate(d.begin() + 1, d.begin() + 8, 0u));
    const auto header_sum = static_cast<std::uint8_t>(data_sum + d[0]);
    switch (checksum_) {
    case Dg5Checksum::DataSum:
        return d[8] == data_sum;
    case Dg5Checksum::HeaderDataSum:
        return d[8] == header_sum;
    case Dg5Checksum::Unchecked:
        return true;
    case Dg5Checksum::Learning:
        break;
    }
    data_sum_ok_ = data_sum_ok_ && d[8] == data_sum;
    header_sum_ok_ = header_sum_ok_ && d[8] == header_sum;
    if (++checked_ == kChecksumRecords)
        checksum_ = data_sum_ok_     ? Dg5Checksum::DataSum
                    : header_sum_ok_ ? Dg5Checksum::HeaderDataSum
                                     : Dg5Checksum::Unchecked;
    return true;
}

Dg5Record Dg5Decoder::record(std::span<const std::uint8_t> d, std::size_t length) const {
    Dg5Record r;
    for (std::size_t i = 0; i < 5; ++i)
        r.fingers[i] = d[1 + i];
    r.pitch = d[6];
    r.roll = d[7];
    r.checksum = d[8];
    if (length == 10)
        r.tail = d[9];
    return r;
}

std::optional<Dg5Record> Dg5Decoder::next() {
    for (;;) {
        const auto d = buffer_.data();
        if (d.empty())
            return std::nullopt;
        if (d[0] != kDg5Header) {
            lose(1);
            continue;
        }
        std::size_t length = length_;
        if (length == 0) {
            if (d.size() < 11 && !(d.size() >= 10 && d[9] == kDg5Header))
                return std::nullopt;
            const auto learnt = learnLength(d);
            if (!learnt) {
                lose(1);
                continue;
            }
            length = *learnt;
        } else {
            const std::size_t need = confirm_next_ ? length + 1 : length;
            if (d.size() < need)
                return std::nullopt;
            if (confirm_next_ && d[length] != kDg5Header) {
                lose(1);
                continue;
            }
        }
        if (!checksumOk(d)) {
            lose(1);
            continue;
        }
        Dg5Record r = record(d, length);
        buffer_.consume(length);
        confirm_next_ = length_ == 0;
        return r;
    }
}

} // namespace handd::drivers::fivedt
