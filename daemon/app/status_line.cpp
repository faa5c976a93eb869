// The one-line status the daemon prints every second (--status, `make run`).
#include "daemon/app/status_line.hpp"

#include <fmt/format.h>

#include "recording/input/record_sink.hpp"
#include "wire/enum_name.hpp"

namespace handd::app {
namespace {

const char* graspName(int g) {
    switch (g) {
    case 1:
        return "GRASPING";
    case 2:
        return "SECURE";
    default:
        return "FREE_HAND";
    }
}

// "connecting", "streaming"; "LOST" in capitals, to stand out in a scrolling terminal.
std::string stateWord(v1::DeviceState state) {
    return wire::enumWord(v1::DeviceState_Name(state), "DEVICE_STATE_",
                          state != v1::DEVICE_STATE_LOST);
}

std::string recordStateText(runtime::RecordState state, int error) {
    switch (state) {
    case runtime::RecordState::Recording:
        return "recording";
    case runtime::RecordState::Stalled:
        return "stalled";
    case runtime::RecordState::Failed:
        return "failed: " + recording::errnoName(error);
    default:
        return "off";
    }
}

} // namespace

std::string recordingText(const runtime::LoopSnapshot& s) {
    std::string line = fmt::format("rec-drops {}", s.record_drops);
    std::string files;
    if (s.input_record_state != runtime::RecordState::Off)
        files = "input " + recordStateText(s.input_record_state, s.input_record_error);
    if (s.frame_record_state != runtime::RecordState::Off)
        files += (files.empty() ? "frames " : ", frames ") +
                 recordStateText(s.frame_record_state, s.frame_record_error);
    return files.empty() ? line : line + " (" + files + ")";
}

// With more than one hand, each hand's glove and tracker come in turn (Runtime::devices:
// 2h, 2h + 1), and each is named by its hand.
std::string deviceLine(const v1::Status& status) {
    std::string line;
    const bool hands = status.devices_size() > 2;
    for (int i = 0; i < status.devices_size(); ++i) {
        const v1::DeviceStatus& d = status.devices(i);
        line += fmt::format("{}{} {} {:.0f} Hz {} resyncs {} errors {} reconnects | ",
                            hands ? fmt::format("hand {} ", d.hand()) : std::string(),
                            d.role() == v1::DEVICE_ROLE_GLOVE ? "glove" : "tracker",
                            stateWord(d.state()), d.sample_rate_hz(), d.resyncs(), d.errors(),
                            d.reconnects());
    }
    return line;
}

std::string statusLine(const runtime::LoopSnapshot& s, const ServerCounts& server,
                       std::uint64_t reload_failures) {
    std::string line =
        fmt::format("tick {:.1f} Hz p99 {}us max {}us missed {} | clients {} "
                    "drops {} {} | ",
                    s.measured_rate_hz, s.jitter_p99_ns / 1000, s.jitter_max_ns / 1000, s.missed,
                    server.clients, server.frames_dropped, recordingText(s));
    // The daemon's own part of a frame's age: from its tick to its last write issued.
    line += server.written_frames == 0
                ? std::string("written - | ")
                : fmt::format("written p99 {}us max {}us | ", server.written_p99_ns / 1000,
                              server.written_max_ns / 1000);
    line += fmt::format("FREE {} CORR {} CONT {}", s.sensor_states[0], s.sensor_states[1],
                        s.sensor_states[2]);
    if (s.has_object)
        line += fmt::format(" | obj {} at ({:.3f}, {:.3f}, {:.3f})", s.object_id,
                            s.object_position[0], s.object_position[1], s.object_position[2]);
    line += fmt::format(" | grasp {}", graspName(s.grasp_state));
    line += fmt::format(" | reload-fails {}", reload_failures);
    if (s.replaying)
        line += s.finished ? " | replay done" : " | replaying";
    return line;
}

} // namespace handd::app
