// SourceStatus + the drawn frame -> the overlay's StatusInfo.
#include "clients/handview/stream/frame_source.hpp"

namespace handd::view {

namespace {

std::string shortName(const std::string& full, std::string_view prefix) {
    return full.rfind(prefix, 0) == 0 ? full.substr(prefix.size()) : full;
}

std::string shapeName(v1::ShapeKind kind) {
    switch (kind) {
    case v1::SHAPE_KIND_SPHERE:
        return "sphere";
    case v1::SHAPE_KIND_CYLINDER:
        return "cylinder";
    case v1::SHAPE_KIND_BOX:
        return "box";
    default:
        return "unknown shape";
    }
}

} // namespace

StatusInfo statusInfo(const SourceStatus& s, const Snapshot* drawn, std::int64_t draw_ns) {
    StatusInfo info;
    info.source = s.source;
    info.connection = s.connection;
    if (s.connected && s.reconnects > 0)
        info.connection += " (reconnected " + std::to_string(s.reconnects) + "x)";
    info.connection_ok = s.connected;
    info.live = s.live;
    info.nominal_tick_hz = s.nominal_tick_hz;
    info.tick_hz = s.tick_hz;
    info.frame_hz = s.frame_hz;
    info.decimation = s.decimation;
    info.latency_receive_ms = s.latency_receive_ms;
    if (s.clock_rtt_ns)
        info.clock_rtt_ms = static_cast<double>(*s.clock_rtt_ns) / 1e6;
    if (drawn != nullptr && s.clock_offset_ns)
        info.latency_draw_ms =
            static_cast<double>(draw_ns + *s.clock_offset_ns - drawn->frame.tick_monotonic_ns()) /
            1e6;
    info.frames_dropped = s.frames_dropped;
    info.frames_conflated = s.frames_conflated;
    info.devices = s.devices;
    if (drawn != nullptr) {
        info.seq = drawn->frame.seq();
        for (const auto& o : drawn->frame.objects()) {
            ObjectLine line;
            line.id = o.id();
            line.shape = "unknown shape";
            if (drawn->welcome)
                for (const auto& w : drawn->welcome->scene().objects())
                    if (w.id() == o.id())
                        line.shape = shapeName(w.shape().kind());
            line.grasp = v1::GraspState_IsValid(o.grasp())
                             ? shortName(v1::GraspState_Name(o.grasp()), "GRASP_STATE_")
                             : std::to_string(o.grasp());
            info.objects.push_back(std::move(line));
        }
    }
    return info;
}

} // namespace handd::view
