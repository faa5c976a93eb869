// Varint length-delimited framing (protobuf's delimited format), with a cap on what is read.
#pragma once

#include <cstddef>
#include <cstdint>
#include <istream>
#include <memory>
#include <string>
#include <string_view>

#include <google/protobuf/message_lite.h>

namespace handd::wire {

using SharedBytes = std::shared_ptr<const std::string>;

// Appends the varint of `value` to `out`.
void appendVarint(std::uint64_t value, std::string& out);
// The bytes appendVarint writes for `value`.
std::size_t varintSize(std::uint64_t value);

// The varint at the start of `bytes`: its length in bytes (1..10) with `value` set, 0 when
// `bytes` ends inside it, -1 when it is no varint (more than 10 bytes).
int decodeVarint(std::string_view bytes, std::uint64_t& value);

// varint(size) + message bytes, ready to write.
SharedBytes encodeDelimited(const google::protobuf::MessageLite& message);
void appendDelimited(const google::protobuf::MessageLite& message, std::string& out);

enum class ReadStatus { Message, NeedMore, TooLarge, BadLength };

// Incremental reader: feed bytes as they arrive, take whole messages out. A declared length
// over the cap is refused before anything is allocated for it.
class DelimitedReader {
public:
    using Status = ReadStatus;

    explicit DelimitedReader(std::size_t max_message_bytes)
        : max_(max_message_bytes) {}

    void append(const char* data, std::size_t n);
    // Room for up to `n` more bytes, to read into directly; commit(k) after writing k.
    char* space(std::size_t n);
    void commit(std::size_t k) { end_ += k; }
    // Message: `out` views the next message, valid until the next append()/space()/next().
    // TooLarge: declaredLength() tells how big the peer claimed it was.
    Status next(std::string_view& out);
    std::uint64_t declaredLength() const { return declared_; }
    // A new cap for the messages still to come (a server raises it once a peer is trusted).
    void setMaxMessageBytes(std::size_t max_message_bytes) { max_ = max_message_bytes; }
    std::size_t buffered() const { return end_ - pos_; }

private:
    std::size_t max_;
    std::string buf_; // [pos_, end_) unread
    std::size_t pos_ = 0;
    std::size_t end_ = 0;
    std::uint64_t declared_ = 0;
};

// One message from a stream (a recording file): End at a clean end of the stream, NeedMore
// when it ends inside a message (truncated), TooLarge / BadLength for a corrupt length.
enum class StreamStatus { Message, End, Truncated, TooLarge, BadLength };
StreamStatus readDelimited(std::istream& in, std::size_t max_message_bytes, std::string& out);

} // namespace handd::wire
