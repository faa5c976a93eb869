// Picks a frame's seq and object fields out of its bytes, skipping the rest unparsed.
#include "clients/lib/object_scan.hpp"

#include <cstdint>

#include "wire/framing.hpp"

namespace handd::client {

namespace {

constexpr std::uint64_t kLengthDelimited = 2;

// The size of the field whose tag was just read from `bytes`, its value included; -1 for a
// wire type the protocol never writes (groups) or bytes cut short.
long long fieldSize(std::string_view bytes, std::uint64_t wire_type) {
    std::uint64_t value = 0;
    switch (wire_type) {
    case 0: {
        const int n = wire::decodeVarint(bytes, value);
        return n > 0 ? n : -1;
    }
    case 1:
        return bytes.size() >= 8 ? 8 : -1;
    case kLengthDelimited: {
        const int n = wire::decodeVarint(bytes, value);
        if (n <= 0 || value > bytes.size() - static_cast<std::size_t>(n))
            return -1;
        return n + static_cast<long long>(value);
    }
    case 5:
        return bytes.size() >= 4 ? 4 : -1;
    default:
        return -1;
    }
}

bool isWanted(std::uint64_t field) {
    return field == v1::Frame::kSeqFieldNumber || field == v1::Frame::kObjectsFieldNumber ||
           field == v1::Frame::kObjectsScopeFieldNumber ||
           field == v1::Frame::kObjectsBaseSeqFieldNumber;
}

// Appends the wanted fields of one Frame's bytes, tags included, to `scratch`.
bool pick(std::string_view frame, std::string& scratch) {
    while (!frame.empty()) {
        std::uint64_t tag = 0;
        const int tag_bytes = wire::decodeVarint(frame, tag);
        if (tag_bytes <= 0)
            return false;
        const long long size =
            fieldSize(frame.substr(static_cast<std::size_t>(tag_bytes)), tag & 7);
        if (size < 0)
            return false;
        const std::size_t whole =
            static_cast<std::size_t>(tag_bytes) + static_cast<std::size_t>(size);
        if (isWanted(tag >> 3))
            scratch.append(frame.substr(0, whole));
        frame.remove_prefix(whole);
    }
    return true;
}

} // namespace

bool scanFrameObjects(std::string_view bytes, v1::Frame& out, std::string& scratch) {
    scratch.clear();
    // Several frame records merge into one frame, as a parse would: their fields in order.
    while (!bytes.empty()) {
        std::uint64_t tag = 0;
        const int tag_bytes = wire::decodeVarint(bytes, tag);
        if (tag_bytes <= 0 || (tag & 7) != kLengthDelimited)
            return false;
        bytes.remove_prefix(static_cast<std::size_t>(tag_bytes));
        std::uint64_t length = 0;
        const int length_bytes = wire::decodeVarint(bytes, length);
        if (length_bytes <= 0 || length > bytes.size() - static_cast<std::size_t>(length_bytes))
            return false;
        bytes.remove_prefix(static_cast<std::size_t>(length_bytes));
        if (!pick(bytes.substr(0, static_cast<std::size_t>(length)), scratch))
            return false;
        bytes.remove_prefix(static_cast<std::size_t>(length));
    }
    return out.ParseFromArray(scratch.data(), static_cast<int>(scratch.size()));
}

} // namespace handd::client
