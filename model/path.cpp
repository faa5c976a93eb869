// Each sensor's recent measured path, for µ's motion over a fixed interval whatever the rates.
#include "model/path.hpp"

#include <algorithm>
#include <cmath>
#include <type_traits>

namespace handd::model {

static_assert(std::is_trivially_default_constructible_v<PathPoint>,
              "the rings' storage must not be written before it is used");

SensorPaths::SensorPaths()
    : capacity_(static_cast<std::size_t>(std::ceil(kMaxTau * kMaxTickHz)) + 2)
    , points_(std::make_unique_for_overwrite<PathPoint[]>(capacity_ * kMaxSensors)) {
    ring_.fill(std::min(kFirstRing, capacity_));
}

// Copies each ring's points alone: the storage past them stays untouched.
SensorPaths::SensorPaths(const SensorPaths& other)
    : capacity_(other.capacity_)
    , points_(std::make_unique_for_overwrite<PathPoint[]>(capacity_ * kMaxSensors)) {
    *this = other;
}

SensorPaths& SensorPaths::operator=(const SensorPaths& other) {
    if (this == &other)
        return *this;
    if (capacity_ != other.capacity_ || !points_) {
        capacity_ = other.capacity_;
        points_ = std::make_unique_for_overwrite<PathPoint[]>(capacity_ * kMaxSensors);
    }
    for (std::size_t s = 0; s < kMaxSensors; ++s)
        std::copy_n(other.slab(s), other.count_[s], slab(s)); // the slots written: [0, count)
    ring_ = other.ring_;
    latest_ = other.latest_;
    count_ = other.count_;
    seen_ = other.seen_;
    hint_ = other.hint_;
    unordered_ = other.unordered_;
    return *this;
}

void SensorPaths::clear() {
    count_.fill(0);
    latest_.fill(0);
    hint_.fill(0);
    unordered_.fill(false);
}

const PathPoint& SensorPaths::point(int sensor, std::size_t age) const {
    const auto s = static_cast<std::size_t>(sensor);
    // (latest - age) mod capacity, age < capacity, without a division: at() looks a dozen
    // points up per query.
    const std::size_t latest = latest_[s];
    const std::size_t slot = age <= latest ? latest - age : latest + ring_[s] - age;
    return slab(s)[slot];
}

// The full ring laid out oldest first, then twice the room (at most capacity_): the ages stay.
void SensorPaths::grow(std::size_t s) {
    PathPoint* base = slab(s);
    const std::size_t oldest = latest_[s] + 1 == ring_[s] ? 0 : latest_[s] + 1;
    std::rotate(base, base + oldest, base + ring_[s]);
    latest_[s] = ring_[s] - 1;
    ring_[s] = std::min(2 * ring_[s], capacity_);
}

void SensorPaths::record(int sensor, double t, const Vec3& p) {
    const auto s = static_cast<std::size_t>(sensor);
    const double since = count_[s] == 0 ? t : seen_[s];
    seen_[s] = t;
    if (count_[s] > 0 && point(sensor, 0).p == p) {
        return;
    }
    unordered_[s] = count_[s] == 0 ? false : unordered_[s] || !(t >= point(sensor, 0).t); // or NaN
    // Full: the oldest point goes only once the one after it is at least kMaxTau older than
    // this one (no query reaches past it), unless the ring has all the room it may have.
    if (count_[s] == ring_[s] && ring_[s] < capacity_ &&
        (unordered_[s] || !(point(sensor, count_[s] - 2).t <= t - kMaxTau)))
        grow(s);
    latest_[s] = count_[s] == 0 || latest_[s] + 1 == ring_[s] ? 0 : latest_[s] + 1;
    count_[s] = std::min(count_[s] + 1, ring_[s]);
    slab(s)[latest_[s]] = PathPoint{t, since, p};
}

Vec3 SensorPaths::at(int sensor, double s, double ramp) const {
    const std::size_t n = count_[static_cast<std::size_t>(sensor)];
    // The youngest point at or before s: ages grow into the past, times fall with them.
    std::size_t lo = 0;
    std::size_t hi = n - 1;
    if (point(sensor, hi).t > s) {
        return point(sensor, hi).p;
    }
    // With times that never fall the answer is the one age a with t(a) <= s < t(a - 1): try
    // the last answer and the one after it before searching.
    const auto i = static_cast<std::size_t>(sensor);
    if (!unordered_[i]) {
        for (std::size_t a = hint_[i]; a <= hint_[i] + 1 && a < n; ++a) {
            if (point(sensor, a).t <= s && (a == 0 || point(sensor, a - 1).t > s)) {
                lo = hi = a;
                break;
            }
        }
    }
    while (lo < hi) {
        const std::size_t mid = (lo + hi) / 2;
        if (point(sensor, mid).t <= s) {
            hi = mid;
        } else {
            lo = mid + 1;
        }
    }
    hint_[i] = lo;
    const PathPoint& before = point(sensor, lo);
    if (lo == 0) {
        return before.p;
    }
    const PathPoint& after = point(sensor, lo - 1);
    const double start = std::max(before.t, std::min(after.t - ramp, after.since));
    if (s <= start) {
        return before.p;
    }
    return before.p + (after.p - before.p) * ((s - start) / (after.t - start));
}

Vec3 SensorPaths::motion(int sensor, double now, double tau) const {
    if (count_[static_cast<std::size_t>(sensor)] < 2) {
        return Vec3(0.0);
    }
    const PathPoint& latest = point(sensor, 0);
    if (now - latest.t >= tau) {
        return Vec3(0.0);
    }
    return latest.p - at(sensor, latest.t - tau, 0.5 * tau);
}

} // namespace handd::model
