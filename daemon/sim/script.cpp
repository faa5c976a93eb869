// Keyframed scripts: joint-space tracks and a tracker path, smoothly interpolated.
#include "daemon/sim/script.hpp"

#include <cmath>

#include "model/motion.hpp"

namespace handd::sim {

namespace {

// Index of the segment [keys[i], keys[i+1]] holding t and the smoothstep blend within it.
template <typename K> bool locate(const std::vector<K>& keys, double t, std::size_t& i, double& w) {
    if (keys.empty()) {
        return false;
    }
    if (t <= keys.front().t) {
        i = 0;
        w = 0.0;
        return true;
    }
    for (i = 0; i + 1 < keys.size(); ++i) {
        if (t < keys[i + 1].t) {
            const double u = (t - keys[i].t) / (keys[i + 1].t - keys[i].t);
            w = u * u * (3.0 - 2.0 * u);
            return true;
        }
    }
    i = keys.size() - 1;
    w = 0.0;
    return true;
}

} // namespace

double sampleKeys(const std::vector<Key>& keys, double t) {
    std::size_t i = 0;
    double w = 0.0;
    if (!locate(keys, t, i, w)) {
        return 0.0;
    }
    if (w == 0.0) {
        return keys[i].value;
    }
    return keys[i].value + w * (keys[i + 1].value - keys[i].value);
}

// Scripts loop: time past the end starts them over (fmod is exact below the duration).
double ScriptedScenario::local(double t) const {
    return t >= duration_ && duration_ > 0.0 ? std::fmod(t, duration_) : t;
}

model::Pose ScriptedScenario::worldFromTracker(double t, int /*hand*/) const {
    t = local(t);
    std::size_t i = 0;
    double w = 0.0;
    if (!locate(path, t, i, w)) {
        return base_tracker;
    }
    model::Vec3 offset = path[i].offset;
    model::Vec3 rotation = path[i].rotation;
    if (w != 0.0) {
        offset += w * (path[i + 1].offset - path[i].offset);
        rotation += w * (path[i + 1].rotation - path[i].rotation);
    }
    return base_tracker * model::Pose{offset, model::rotationFromVector(rotation)};
}

model::JointAngles ScriptedScenario::angles(double t, int /*hand*/) const {
    t = local(t);
    model::JointAngles a = base_angles;
    for (const JointTrack& track : tracks) {
        const double v = sampleKeys(track.keys, t);
        for (std::size_t j = 0; j < a.size(); ++j) {
            a[j] += v * track.direction[j];
        }
    }
    return a;
}

} // namespace handd::sim
