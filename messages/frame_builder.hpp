// TickResult -> v1::Frame, Model + scene -> v1::Welcome, a new scene -> its Event: the model's
// data on the wire.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "handd/v1/handd.pb.h"
#include "model/model.hpp"
#include "wire/version.hpp"

namespace handd::messages {

using wire::kProtocolMajor;
using wire::kProtocolMinor;

// Which device samples one hand's part of a tick used (hands after the first: FrameTiming's
// own fields are hand 0's). A sample_ns of -1: no sample yet.
struct HandTiming {
    std::int64_t glove_sample_ns = -1;
    std::int64_t tracker_sample_ns = -1;
    bool glove_stale = true;
    bool tracker_stale = true;
    model::Pose raw_world_from_tracker;
    bool tracker_filtered = false;
};

// When the tick ran and which device samples it used. A sample_ns of -1: no sample yet.
struct FrameTiming {
    std::uint64_t seq = 0;
    std::int64_t tick_monotonic_ns = 0;
    std::int64_t tick_wall_ns = 0;
    std::int64_t glove_sample_ns = -1;   // CLOCK_MONOTONIC of the glove sample used
    std::int64_t tracker_sample_ns = -1; // CLOCK_MONOTONIC of the tracker sample used
    bool glove_stale = true; // the sample does not stand for the device now (docs/protocol.md)
    bool tracker_stale = true;
    // The tracker's pose before the filter, and whether the filter ran: the frame's `wrist`
    // (its filtered pose is the model's, TickResult's measured wrist).
    model::Pose raw_world_from_tracker;
    bool tracker_filtered = false;
    // Hands 1 .. hand_count - 1 (other_hands[h - 1]): the runtime fills these when it drives
    // two hands; hand 0's timing is the fields above.
    std::array<HandTiming, model::kMaxHands - 1> other_hands{};
};

struct WelcomeInfo {
    std::string daemon_version;
    double tick_rate_hz = 1000.0;
    std::int64_t monotonic_ns = 0; // both clocks read at one instant
    std::int64_t wall_ns = 0;
    std::vector<v1::DeviceStatus> devices; // as the session starts
};

// Which objects a frame lists (docs/protocol.md, "Object deltas").
enum class FrameObjects {
    // Those the step changed (result.changed_objects): OBJECTS_SCOPE_CHANGED since the frame
    // before (seq - 1), or COMPLETE when that is every object (a result's first step).
    Changed,
    All, // every object: OBJECTS_SCOPE_COMPLETE
};

// Fills every field of `out` (all contents); reuses its repeated fields' storage, so a
// Frame kept across ticks allocates nothing once warm. The server strips what a
// subscription does not ask for, and writes every object for the sessions that need them.
// The top-level hand fields are hand 0's; with result.hand_count 2 `hands` holds both hands
// (hand 0 a second time), with 1 it is empty, so a one-hand frame is what minor 8 sent.
void buildFrame(const model::Model& model, const model::TickResult& result,
                const FrameTiming& timing, v1::Frame& out,
                FrameObjects objects = FrameObjects::Changed);

v1::Welcome buildWelcome(const model::Model& model, std::span<const model::Object> objects,
                         const WelcomeInfo& info);

// The scene as the Welcome and the SceneChanged event carry it.
void toProto(std::span<const model::Object> objects, v1::Scene& out);

// The event that tells clients of a new scene: messages/scene_event.hpp.

} // namespace handd::messages
