// Each sensor's recent measured path, for µ's motion over a fixed interval whatever the rates.
#pragma once

#include <array>
#include <cstddef>
#include <memory>

#include "model/params.hpp"
#include "model/types.hpp"

namespace handd::model {

// One point of a path: the tick time at which the measured centre took this value, and the
// time of the tick before it, when it was last seen at the previous value.
// Trivial, so that the rings' storage is left untouched until a point is written there.
struct PathPoint {
    double t;
    double since;
    Vec3 p;
};

// Rings of path points, one per sensor, in one buffer sized once so that recording never
// allocates. A point is added only when the centre changes: a device sample held over
// several ticks is one point, at the tick that first saw it.
//
// Each sensor has room for a point every tick at kMaxTickHz over kMaxTau (2,002 points), but
// its ring starts at kFirstRing points and doubles, in place, only when the oldest point could
// still be needed: while the point after it is younger than kMaxTau before the newest. So a
// ring holds what the queries can reach (about 0.1 s of ticks and a few more: 128 points at
// 1 kHz), the storage beyond it is never touched (nor counted in the daemon's memory), and
// the answers are those of a ring of all 2,002 points wherever the path's times never fall
// (a point older than the one before kMaxTau is never looked up: motion() asks for the path
// at latest - tau, tau <= kMaxTau). A path whose time fell keeps every point from then on,
// up to the full room.
class SensorPaths {
public:
    SensorPaths();
    SensorPaths(const SensorPaths& other);
    SensorPaths& operator=(const SensorPaths& other);
    SensorPaths(SensorPaths&&) noexcept = default;
    SensorPaths& operator=(SensorPaths&&) noexcept = default;

    void record(int sensor, double t, const Vec3& p);

    // The motion over the interval `tau` that ends at the sensor's latest point (its
    // latest distinct sample), or zero once it has not moved for `tau` by time `now`.
    // Between points the path is linear (a first-order hold), except that a point after a
    // still spell ramps in over at most tau / 2: the finger started moving within a device
    // period of it, not at the last change long before. A point after a gap in the ticks
    // (a late loop skipping deadlines) ramps in over the whole gap, since the finger moved
    // all through it unseen. Before the oldest point the path is at the oldest point.
    Vec3 motion(int sensor, double now, double tau) const;

    void clear();

    // The points sensor's ring holds room for now (tests: how far it grew).
    std::size_t ringSize(int sensor) const { return ring_[static_cast<std::size_t>(sensor)]; }
    static constexpr std::size_t kFirstRing = 32;

private:
    void grow(std::size_t s);
    PathPoint* slab(std::size_t s) const { return points_.get() + s * capacity_; }

    // The path at time s, for s at or before the latest point.
    Vec3 at(int sensor, double s, double ramp) const;
    const PathPoint& point(int sensor, std::size_t age) const; // age 0: the latest

    std::size_t capacity_;                          // the most points a sensor's ring may hold
    std::unique_ptr<PathPoint[]> points_;           // capacity_ a sensor, written only where used
    std::array<std::size_t, kMaxSensors> ring_{};   // the ring's size now, <= capacity_
    std::array<std::size_t, kMaxSensors> latest_{}; // slot of the latest point
    std::array<std::size_t, kMaxSensors> count_{};
    std::array<double, kMaxSensors> seen_{}; // time of the sensor's previous record()
    // at()'s last answer (an age) per sensor: the next query's is mostly the same or one older,
    // which two probes confirm where the search takes a dozen. Used only while the sensor's
    // points have times that never fall, where the answer is the one age that brackets s.
    // Written by the const queries: a State's paths are read by the one thread stepping it.
    mutable std::array<std::size_t, kMaxSensors> hint_{};
    std::array<bool, kMaxSensors> unordered_{}; // a point's time fell below the one before
};

} // namespace handd::model
