// Subscriptions and the per-contents frame encoding.
#include "daemon/server/subscription.hpp"

#include <algorithm>
#include <cmath>

namespace handd::server {

namespace {

bool has(ContentMask mask, v1::Content c) {
    return (mask & (1u << c)) != 0;
}

} // namespace

SessionSubscription fromHello(const v1::Subscription& requested) {
    SessionSubscription sub;
    ContentMask mask = 0;
    for (int c : requested.contents())
        if (c > v1::CONTENT_UNSPECIFIED && c <= v1::CONTENT_OPENXR_JOINTS)
            mask |= 1u << c;
    sub.contents = mask == 0 ? kAllContents : mask;
    sub.decimation = std::clamp<std::uint32_t>(requested.decimation(), 1, kMaxDecimation);
    sub.every_frame = requested.delivery() == v1::DELIVERY_EVERY_FRAME;
    sub.no_frames = requested.no_frames();
    const double rate = requested.max_rate_hz();
    if (!sub.every_frame && rate > 0.0) // NaN fails the comparison: no limit
        sub.max_rate_hz = std::isinf(rate) ? 0.0 : std::max(rate, kMinMaxRateHz);
    sub.paced = !sub.every_frame && !sub.no_frames && requested.paced();
    return sub;
}

v1::Subscription toProto(const SessionSubscription& sub) {
    v1::Subscription out;
    for (int c = v1::CONTENT_MEASURED_HAND; c <= v1::CONTENT_OPENXR_JOINTS; ++c)
        if (has(sub.contents, static_cast<v1::Content>(c)))
            out.add_contents(static_cast<v1::Content>(c));
    out.set_decimation(sub.decimation);
    out.set_delivery(sub.every_frame ? v1::DELIVERY_EVERY_FRAME : v1::DELIVERY_LATEST);
    out.set_no_frames(sub.no_frames);
    out.set_max_rate_hz(sub.max_rate_hz);
    out.set_paced(sub.paced);
    return out;
}

wire::SharedBytes encodeFrameMessage(const v1::Frame& frame, ContentMask contents) {
    // ServerMessage.frame is field 2, length-delimited: tag byte (2 << 3) | 2. Writing the
    // envelope by hand spares a copy of the whole frame into a ServerMessage.
    constexpr char kFrameTag = 0x12;
    auto bytes = std::make_shared<std::string>();
    std::string body;
    if (contents == kAllContents) {
        body = frame.SerializeAsString();
    } else {
        v1::Frame subset;
        subset.set_seq(frame.seq());
        subset.set_tick(frame.tick());
        subset.set_time_s(frame.time_s());
        subset.set_tick_monotonic_ns(frame.tick_monotonic_ns());
        subset.set_tick_wall_ns(frame.tick_wall_ns());
        *subset.mutable_glove() = frame.glove();
        *subset.mutable_tracker() = frame.tracker();
        if (has(contents, v1::CONTENT_MEASURED_HAND))
            *subset.mutable_measured() = frame.measured();
        if (has(contents, v1::CONTENT_CORRECTED_HAND))
            *subset.mutable_corrected() = frame.corrected();
        if (has(contents, v1::CONTENT_SENSORS))
            *subset.mutable_sensors() = frame.sensors();
        if (has(contents, v1::CONTENT_OBJECTS))
            *subset.mutable_objects() = frame.objects();
        if (has(contents, v1::CONTENT_OPENXR_JOINTS))
            *subset.mutable_openxr_joints() = frame.openxr_joints();
        body = subset.SerializeAsString();
    }
    std::string envelope;
    envelope.push_back(kFrameTag);
    wire::appendVarint(body.size(), envelope);
    bytes->reserve(envelope.size() + body.size() + 10);
    wire::appendVarint(envelope.size() + body.size(), *bytes);
    bytes->append(envelope);
    bytes->append(body);
    return bytes;
}

wire::SharedBytes encodeServerMessage(const v1::ServerMessage& message) {
    return wire::encodeDelimited(message);
}

} // namespace handd::server
