// Frame encoding: the whole frame into one buffer, subsets cut from its fields.
#include "daemon/server/frame_encoding.hpp"

#include <stdexcept>
#include <string_view>

namespace handd::server {

namespace {

using wire::varintSize;

// ServerMessage.frame is field 2, length-delimited: tag byte (2 << 3) | 2.
constexpr char kFrameTag = 0x12;

// The Frame fields each content stands for; other fields (seq, times, sample ages, and any
// field of a newer minor) are always kept.
bool keepField(std::uint64_t field, ContentMask contents) {
    auto has = [&](v1::Content c) { return (contents & (1u << c)) != 0; };
    switch (field) {
    case v1::Frame::kMeasuredFieldNumber:
        return has(v1::CONTENT_MEASURED_HAND);
    case v1::Frame::kCorrectedFieldNumber:
        return has(v1::CONTENT_CORRECTED_HAND);
    case v1::Frame::kSensorsFieldNumber:
        return has(v1::CONTENT_SENSORS);
    case v1::Frame::kObjectsFieldNumber:
    case v1::Frame::kObjectsScopeFieldNumber:
    case v1::Frame::kObjectsBaseSeqFieldNumber:
        return has(v1::CONTENT_OBJECTS);
    case v1::Frame::kOpenxrJointsFieldNumber:
        return has(v1::CONTENT_OPENXR_JOINTS);
    default:
        return true;
    }
}

// One top-level field of a serialised Frame: its number and its bytes (tag included).
// False at the end, or at bytes that are no field (never from encodeFrameMessage).
bool nextField(std::string_view& body, std::uint64_t& field, std::string_view& bytes) {
    std::uint64_t tag = 0;
    const int tag_len = wire::decodeVarint(body, tag);
    if (tag_len <= 0)
        return false;
    std::size_t len = static_cast<std::size_t>(tag_len);
    switch (tag & 7) {
    case 0: { // varint
        std::uint64_t ignored = 0;
        const int n = wire::decodeVarint(body.substr(len), ignored);
        if (n <= 0)
            return false;
        len += static_cast<std::size_t>(n);
        break;
    }
    case 1: // fixed64
        len += 8;
        break;
    case 2: { // length-delimited
        std::uint64_t size = 0;
        const int n = wire::decodeVarint(body.substr(len), size);
        if (n <= 0 || size > body.size())
            return false;
        len += static_cast<std::size_t>(n) + static_cast<std::size_t>(size);
        break;
    }
    case 5: // fixed32
        len += 4;
        break;
    default:
        return false;
    }
    if (len > body.size())
        return false;
    field = tag >> 3;
    bytes = body.substr(0, len);
    body.remove_prefix(len);
    return true;
}

// The HandFrame fields each content stands for (minor 9: the contents apply to every hand).
bool keepHandField(std::uint64_t field, ContentMask contents) {
    auto has = [&](v1::Content c) { return (contents & (1u << c)) != 0; };
    switch (field) {
    case v1::HandFrame::kMeasuredFieldNumber:
        return has(v1::CONTENT_MEASURED_HAND);
    case v1::HandFrame::kCorrectedFieldNumber:
        return has(v1::CONTENT_CORRECTED_HAND);
    case v1::HandFrame::kSensorsFieldNumber:
        return has(v1::CONTENT_SENSORS);
    case v1::HandFrame::kOpenxrJointsFieldNumber:
        return has(v1::CONTENT_OPENXR_JOINTS);
    default:
        return true;
    }
}

// The body of a length-delimited field's bytes (tag and length included).
std::string_view delimitedBody(std::string_view bytes) {
    std::uint64_t value = 0;
    const int tag_len = wire::decodeVarint(bytes, value);
    if (tag_len <= 0)
        throw std::logic_error("frameSubsetMessage: not a field");
    bytes.remove_prefix(static_cast<std::size_t>(tag_len));
    const int len_len = wire::decodeVarint(bytes, value);
    if (len_len <= 0 || bytes.size() - static_cast<std::size_t>(len_len) != value)
        throw std::logic_error("frameSubsetMessage: not a length-delimited field");
    return bytes.substr(static_cast<std::size_t>(len_len));
}

// The kept bytes of one HandFrame body.
std::size_t handBodySize(std::string_view body, ContentMask contents) {
    std::size_t kept = 0;
    std::uint64_t field = 0;
    std::string_view bytes;
    for (std::string_view rest = body; nextField(rest, field, bytes);)
        if (keepHandField(field, contents))
            kept += bytes.size();
    return kept;
}

// What of a top-level Frame field `contents` keeps, as bytes: a hand of `hands` is cut to
// the contents like the frame's own fields; any other field is kept whole or not at all.
std::size_t keptSize(std::uint64_t field, std::string_view bytes, ContentMask contents) {
    if (field != v1::Frame::kHandsFieldNumber)
        return keepField(field, contents) ? bytes.size() : 0;
    const std::size_t body = handBodySize(delimitedBody(bytes), contents);
    return varintSize(static_cast<std::uint64_t>(field) << 3 | 2) + varintSize(body) + body;
}

void appendKept(std::uint64_t field, std::string_view bytes, ContentMask contents,
                std::string& out) {
    if (field != v1::Frame::kHandsFieldNumber) {
        if (keepField(field, contents))
            out.append(bytes);
        return;
    }
    const std::string_view body = delimitedBody(bytes);
    wire::appendVarint(static_cast<std::uint64_t>(field) << 3 | 2, out);
    wire::appendVarint(handBodySize(body, contents), out);
    std::uint64_t inner = 0;
    std::string_view inner_bytes;
    for (std::string_view rest = body; nextField(rest, inner, inner_bytes);)
        if (keepHandField(inner, contents))
            out.append(inner_bytes);
}

// The Frame inside a message of encodeFrameMessage().
std::string_view frameBody(const std::string& message) {
    std::string_view rest(message);
    std::uint64_t value = 0;
    const int prefix = wire::decodeVarint(rest, value);
    if (prefix <= 0 || rest.size() < static_cast<std::size_t>(prefix) + 1 ||
        rest[static_cast<std::size_t>(prefix)] != kFrameTag)
        throw std::logic_error("frameSubsetMessage: not a frame message");
    rest.remove_prefix(static_cast<std::size_t>(prefix) + 1);
    const int body_len = wire::decodeVarint(rest, value);
    if (body_len <= 0 || rest.size() - static_cast<std::size_t>(body_len) != value)
        throw std::logic_error("frameSubsetMessage: not a frame message");
    return rest.substr(static_cast<std::size_t>(body_len));
}

} // namespace

wire::SharedBytes encodeFrameMessage(const v1::Frame& frame) {
    const std::size_t body = frame.ByteSizeLong(); // caches every submessage's size
    const std::size_t envelope = 1 + varintSize(body) + body;
    auto bytes = std::make_shared<std::string>();
    bytes->reserve(varintSize(envelope) + envelope);
    wire::appendVarint(envelope, *bytes);
    bytes->push_back(kFrameTag);
    wire::appendVarint(body, *bytes);
    const std::size_t at = bytes->size();
    bytes->resize(at + body);
    auto* start = reinterpret_cast<std::uint8_t*>(bytes->data() + at);
    if (frame.SerializeWithCachedSizesToArray(start) != start + body)
        throw std::logic_error("encodeFrameMessage: the frame changed while it was encoded");
    return bytes;
}

wire::SharedBytes frameSubsetMessage(const wire::SharedBytes& whole, ContentMask contents) {
    if ((contents & kAllContents) == kAllContents)
        return whole;
    const std::string_view body = frameBody(*whole);
    // Two passes over the fields' tags (a few dozen): the size first, so that the prefixes
    // go before the fields and everything is one buffer of the right size.
    std::size_t kept = 0;
    std::uint64_t field = 0;
    std::string_view bytes;
    for (std::string_view rest = body; nextField(rest, field, bytes);)
        kept += keptSize(field, bytes, contents);
    const std::size_t envelope = 1 + varintSize(kept) + kept;
    auto out = std::make_shared<std::string>();
    out->reserve(varintSize(envelope) + envelope);
    wire::appendVarint(envelope, *out);
    out->push_back(kFrameTag);
    wire::appendVarint(kept, *out);
    for (std::string_view rest = body; nextField(rest, field, bytes);)
        appendKept(field, bytes, contents, *out);
    return out;
}

wire::SharedBytes objectsFrameMessage(const wire::SharedBytes& whole, ContentMask contents,
                                      const wire::ObjectMirror& mirror, std::uint64_t base,
                                      bool* complete_out) {
    if ((contents & (1u << v1::CONTENT_OBJECTS)) == 0)
        return frameSubsetMessage(whole, contents);
    const std::string_view body = frameBody(*whole);
    auto kept = [&](std::uint64_t f) {
        return f != v1::Frame::kObjectsFieldNumber && f != v1::Frame::kObjectsScopeFieldNumber &&
               f != v1::Frame::kObjectsBaseSeqFieldNumber && keepField(f, contents);
    };
    std::size_t size = mirror.objectsBytes(base) + 2 + 1 + 10; // scope, base's tag and varint
    std::uint64_t field = 0;
    std::string_view bytes;
    for (std::string_view rest = body; nextField(rest, field, bytes);)
        if (kept(field))
            size += keptSize(field, bytes, contents);
    std::string frame;
    frame.reserve(size);
    // In field order, the objects where they were: a parser takes any order, a reader of the
    // bytes need not.
    bool objects_written = false;
    std::size_t listed = 0;
    auto writeObjects = [&] {
        objects_written = true;
        listed = mirror.appendObjects(base, frame);
    };
    for (std::string_view rest = body; nextField(rest, field, bytes);) {
        if (!objects_written && field > v1::Frame::kObjectsFieldNumber)
            writeObjects();
        if (kept(field))
            appendKept(field, bytes, contents, frame);
    }
    if (!objects_written)
        writeObjects();
    const bool complete = listed == mirror.size();
    if (complete_out)
        *complete_out = complete;
    frame.push_back(static_cast<char>(v1::Frame::kObjectsScopeFieldNumber << 3));
    wire::appendVarint(complete ? v1::OBJECTS_SCOPE_COMPLETE : v1::OBJECTS_SCOPE_CHANGED, frame);
    if (!complete) {
        frame.push_back(static_cast<char>(v1::Frame::kObjectsBaseSeqFieldNumber << 3));
        wire::appendVarint(base, frame);
    }
    const std::size_t envelope = 1 + varintSize(frame.size()) + frame.size();
    auto out = std::make_shared<std::string>();
    out->reserve(varintSize(envelope) + envelope);
    wire::appendVarint(envelope, *out);
    out->push_back(kFrameTag);
    wire::appendVarint(frame.size(), *out);
    out->append(frame);
    return out;
}

wire::SharedBytes FrameEncodings::getObjects(std::uint64_t publication, const v1::Frame& frame,
                                             ContentMask contents, const wire::ObjectMirror& mirror,
                                             std::uint64_t base) {
    const ContentMask mask = contents & kAllContents;
    Slot& slot = slots_[publication % kDepth];
    std::lock_guard lock(slot.mutex);
    const bool own = publication != 0 && slot.publication <= publication;
    if (own && slot.publication != publication) {
        slot.publication = publication;
        slot.by_mask.fill(nullptr);
        slot.objects.clear();
    }
    if (own)
        for (const auto& o : slot.objects)
            if (o.base == base && o.mask == mask)
                return o.bytes;
    wire::SharedBytes whole = own ? slot.by_mask[kAllContents] : nullptr;
    if (!whole) {
        whole = encodeFrameMessage(frame);
        made_.fetch_add(1, std::memory_order_relaxed);
        if (own)
            slot.by_mask[kAllContents] = whole;
    }
    bool complete = false;
    wire::SharedBytes bytes = objectsFrameMessage(whole, mask, mirror, base, &complete);
    made_.fetch_add(1, std::memory_order_relaxed);
    if (complete)
        complete_.fetch_add(1, std::memory_order_relaxed);
    if (own && slot.objects.size() < kObjectEncodings)
        slot.objects.push_back({base, mask, bytes});
    return bytes;
}

wire::SharedBytes FrameEncodings::get(std::uint64_t publication, const v1::Frame& frame,
                                      ContentMask contents) {
    Slot& slot = slots_[publication % kDepth];
    std::lock_guard lock(slot.mutex);
    if (slot.publication != publication) {
        if (publication < slot.publication)
            return make(nullptr, frame, contents); // a newer frame has the slot
        slot.publication = publication;
        slot.by_mask.fill(nullptr);
        slot.objects.clear();
    }
    return make(&slot, frame, contents);
}

// With a slot (its mutex held), what it has already or what is made into it.
wire::SharedBytes FrameEncodings::make(Slot* slot, const v1::Frame& frame, ContentMask contents) {
    const ContentMask mask = contents & kAllContents;
    if (slot && slot->by_mask[mask])
        return slot->by_mask[mask];
    wire::SharedBytes whole = slot ? slot->by_mask[kAllContents] : nullptr;
    if (!whole) {
        whole = encodeFrameMessage(frame);
        made_.fetch_add(1, std::memory_order_relaxed);
        if (slot)
            slot->by_mask[kAllContents] = whole;
    }
    if (mask == kAllContents)
        return whole;
    wire::SharedBytes subset = frameSubsetMessage(whole, mask);
    made_.fetch_add(1, std::memory_order_relaxed);
    if (slot)
        slot->by_mask[mask] = subset;
    return subset;
}

} // namespace handd::server
