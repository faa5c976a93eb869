// The newest frames of one hand, by tick time: the one nearest a time, or the newest moved on.
#include "clients/openxr/hand_ring.hpp"

#include <algorithm>

namespace handd::openxr {

void HandRing::push(const HandSample& sample) {
    if (count_ > 0 && sample.tick_ns <= newest().tick_ns)
        return;
    if (count_ < kCapacity) {
        slots_[(first_ + count_) % kCapacity] = sample;
        ++count_;
    } else {
        slots_[first_] = sample;
        first_ = (first_ + 1) % kCapacity;
    }
}

Pick HandRing::sampleAt(std::int64_t t_ns, HandSample& out) const {
    HandSample before;
    double s = 0.0;
    const Pick pick = copyFor(t_ns, out, before, s);
    if (pick == Pick::Extrapolated && s > 0.0) {
        const HandSample newest_copy = out;
        extrapolate(before, newest_copy, s, out);
    }
    return pick;
}

Pick HandRing::copyFor(std::int64_t t_ns, HandSample& out, HandSample& before, double& s) const {
    s = 0.0;
    if (count_ == 0)
        return Pick::None;
    const HandSample& last = newest();
    const std::int64_t period =
        count_ >= 2 ? (last.tick_ns - at(0).tick_ns) / static_cast<std::int64_t>(count_ - 1) : 0;
    // Older than the ring: the frames of that time were dropped (or never read); answering
    // with the oldest kept one would give a pose up to the ring's length off, as tracked.
    if (t_ns < at(0).tick_ns - period)
        return Pick::None;
    if (t_ns > last.tick_ns) {
        out = last;
        out.frame_period_ns = period;
        if (count_ >= 2) {
            before = at(count_ - 2);
            const double interval = static_cast<double>(last.tick_ns - before.tick_ns);
            s = std::min(1.0, static_cast<double>(t_ns - last.tick_ns) / interval);
        }
        return Pick::Extrapolated;
    }
    // The first sample not older than t; the ring is ordered by tick time.
    std::size_t lo = 0, hi = count_ - 1;
    while (lo < hi) {
        const std::size_t mid = (lo + hi) / 2;
        if (at(mid).tick_ns < t_ns)
            lo = mid + 1;
        else
            hi = mid;
    }
    if (lo > 0 && t_ns - at(lo - 1).tick_ns <= at(lo).tick_ns - t_ns)
        --lo;
    out = at(lo);
    out.frame_period_ns = period;
    return Pick::Nearest;
}

void extrapolate(const HandSample& before, const HandSample& newest, double s, HandSample& out) {
    out = newest;
    out.tick_ns = newest.tick_ns + static_cast<std::int64_t>(
                                       s * static_cast<double>(newest.tick_ns - before.tick_ns));
    for (int j = 0; j < kJoints; ++j) {
        const JointPose& a = before.joints[static_cast<std::size_t>(j)];
        const JointPose& b = newest.joints[static_cast<std::size_t>(j)];
        JointPose& o = out.joints[static_cast<std::size_t>(j)];
        o.position = b.position + (b.position - a.position) * s;
        // The rotation that took a to b, taken on by s more from b (the shorter way round).
        glm::dquat step = b.orientation * glm::inverse(a.orientation);
        if (step.w < 0.0)
            step = -step;
        const double angle = glm::angle(step);
        const glm::dvec3 axis = angle > 1e-12 ? glm::axis(step) : glm::dvec3(0.0, 0.0, 1.0);
        o.orientation = glm::normalize(glm::angleAxis(angle * s, axis) * b.orientation);
    }
}

} // namespace handd::openxr
