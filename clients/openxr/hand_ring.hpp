// The newest frames of one hand, by tick time: the one nearest a time, or the newest moved on.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

namespace handd::openxr {

inline constexpr int kJoints = 26; // XR_HAND_JOINT_COUNT_EXT

struct JointPose {
    glm::dvec3 position{0.0};
    glm::dquat orientation{1.0, 0.0, 0.0, 0.0};
    double radius = 0.0;
};

// One hand of one frame as the layer keeps it: the joints in handd's scene frame and what
// the frame said of its devices.
struct HandSample {
    std::int64_t tick_ns = 0; // the frame's tick_monotonic_ns
    bool glove_valid = false, glove_stale = true;
    bool tracker_valid = false, tracker_stale = true;
    std::int64_t tracker_age_ns = 0; // tick time minus the tracker sample's time
    // Set by the ring on the copies it gives: its mean interval between frames (0 with one
    // frame), which bounds how far from its frame a time is still tracked (handHealth).
    std::int64_t frame_period_ns = 0;
    std::array<JointPose, kJoints> joints{};
};

// How the sample returned for a time was found.
enum class Pick { None, Nearest, Extrapolated };

// A fixed ring of the newest samples, in the order they came (tick times increasing).
// Not thread-safe: HandStore guards it.
class HandRing {
public:
    static constexpr std::size_t kCapacity = 512; // half a second of frames at 1 kHz

    // A sample not newer than the newest is dropped (a daemon's ticks only increase; after a
    // reconnection the ring is cleared first).
    void push(const HandSample& sample);
    void clear() { count_ = 0; }
    std::size_t size() const { return count_; }
    const HandSample& newest() const { return at(count_ - 1); }

    // The sample for `t_ns`: the one nearest it (the older of two equally near), or, after
    // the newest, the newest moved on by its velocity since the one before for at most one
    // frame period (Pick::Extrapolated; the frame's own values when there is no earlier
    // one). Pick::None when the ring is empty, or when `t_ns` is before the oldest kept
    // frame by more than a frame period (the ring's mean interval; any time before it with
    // one frame): the frames of that time are gone, and the oldest is not the hand then.
    Pick sampleAt(std::int64_t t_ns, HandSample& out) const;
    // sampleAt's copies alone, for a caller that extrapolates after letting go of a lock:
    // Pick::Extrapolated gives the newest in `out`, the one before in `before` (when `s` > 0)
    // and the fraction of a frame period to move on by in `s` (0..1).
    Pick copyFor(std::int64_t t_ns, HandSample& out, HandSample& before, double& s) const;

private:
    const HandSample& at(std::size_t i) const { return slots_[(first_ + i) % kCapacity]; }

    std::array<HandSample, kCapacity> slots_{};
    std::size_t first_ = 0, count_ = 0;
};

// `newest` moved on from `before` by fraction `s` (0..1) of the interval between them:
// positions linearly, orientations along the rotation from `before` to `newest`.
void extrapolate(const HandSample& before, const HandSample& newest, double s, HandSample& out);

} // namespace handd::openxr
