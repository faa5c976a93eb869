// Varint length-delimited framing (protobuf's delimited format), with a cap on what is read.
#include "wire/framing.hpp"

#include <cstring>

namespace handd::wire {

// A 64-bit value needs at most 10 varint bytes; more is garbage, not a length.
constexpr int kMaxVarintBytes = 10;

void appendVarint(std::uint64_t value, std::string& out) {
    while (value >= 0x80) {
        out.push_back(static_cast<char>((value & 0x7f) | 0x80));
        value >>= 7;
    }
    out.push_back(static_cast<char>(value));
}

std::size_t varintSize(std::uint64_t value) {
    std::size_t n = 1;
    while (value >= 0x80) {
        value >>= 7;
        ++n;
    }
    return n;
}

int decodeVarint(std::string_view bytes, std::uint64_t& value) {
    value = 0;
    for (int i = 0; i < kMaxVarintBytes; ++i) {
        if (static_cast<std::size_t>(i) >= bytes.size())
            return 0;
        const auto byte = static_cast<std::uint8_t>(bytes[static_cast<std::size_t>(i)]);
        value |= static_cast<std::uint64_t>(byte & 0x7f) << (7 * i);
        if ((byte & 0x80) == 0)
            return i + 1;
    }
    return -1;
}

void appendDelimited(const google::protobuf::MessageLite& message, std::string& out) {
    appendVarint(message.ByteSizeLong(), out);
    message.AppendToString(&out);
}

SharedBytes encodeDelimited(const google::protobuf::MessageLite& message) {
    auto bytes = std::make_shared<std::string>();
    bytes->reserve(message.ByteSizeLong() + kMaxVarintBytes);
    appendDelimited(message, *bytes);
    return bytes;
}

void DelimitedReader::append(const char* data, std::size_t n) {
    std::memcpy(space(n), data, n);
    commit(n);
}

char* DelimitedReader::space(std::size_t n) {
    // Slide the unread bytes to the front before growing: the buffer stays about one
    // partial message plus one read long.
    if (pos_ > 0 && (pos_ == end_ || buf_.size() - end_ < n)) {
        std::memmove(buf_.data(), buf_.data() + pos_, end_ - pos_);
        end_ -= pos_;
        pos_ = 0;
    }
    if (buf_.size() - end_ < n)
        buf_.resize(end_ + n);
    return buf_.data() + end_;
}

DelimitedReader::Status DelimitedReader::next(std::string_view& out) {
    const std::string_view unread(buf_.data() + pos_, end_ - pos_);
    std::uint64_t length = 0;
    const int used = decodeVarint(unread, length);
    if (used == 0)
        return Status::NeedMore;
    if (used < 0)
        return Status::BadLength;
    declared_ = length;
    if (length > max_)
        return Status::TooLarge;
    if (unread.size() - static_cast<std::size_t>(used) < length)
        return Status::NeedMore;
    out = unread.substr(static_cast<std::size_t>(used), length);
    pos_ += static_cast<std::size_t>(used) + length;
    return Status::Message;
}

StreamStatus readDelimited(std::istream& in, std::size_t max_message_bytes, std::string& out) {
    char head[kMaxVarintBytes];
    int n = 0;
    std::uint64_t length = 0;
    for (;;) {
        const int c = in.get();
        if (c == std::char_traits<char>::eof())
            return n == 0 ? StreamStatus::End : StreamStatus::Truncated;
        head[n++] = static_cast<char>(c);
        const int used = decodeVarint(std::string_view(head, static_cast<std::size_t>(n)), length);
        if (used > 0)
            break;
        if (used < 0 || n == kMaxVarintBytes)
            return StreamStatus::BadLength;
    }
    if (length > max_message_bytes)
        return StreamStatus::TooLarge;
    out.resize(length);
    in.read(out.data(), static_cast<std::streamsize>(length));
    if (static_cast<std::uint64_t>(in.gcount()) != length)
        return StreamStatus::Truncated;
    return StreamStatus::Message;
}

} // namespace handd::wire
