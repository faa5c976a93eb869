// Keyframed scripts: joint-space tracks and a tracker path, smoothly interpolated.
#pragma once

#include <string>
#include <vector>

#include "daemon/sim/scenario.hpp"

namespace handd::sim {

struct Key {
    double t = 0.0;
    double value = 0.0;
};

// Adds value(t) * direction to the base posture; direction is per unit of value.
struct JointTrack {
    model::JointAngles direction{};
    std::vector<Key> keys;
};

// The tracker's offset from the base pose: translation and Euler rotation vector.
struct PoseKey {
    double t = 0.0;
    model::Vec3 offset{0.0};
    model::Vec3 rotation{0.0};
};

// Value of a key track at t: smoothstep between neighbours, held outside the keys.
double sampleKeys(const std::vector<Key>& keys, double t);

class ScriptedScenario : public Scenario {
public:
    std::string name_;
    std::string description_;
    double duration_ = 1.0;
    std::vector<model::Object> scene_;
    model::Pose base_tracker;
    model::JointAngles base_angles{};
    std::vector<JointTrack> tracks;
    std::vector<PoseKey> path;
    model::Side side_ = model::Side::Right;
    bool palm_sensors_ = false; // the hand needs its palm sensors

    using Scenario::angles;
    using Scenario::side;
    using Scenario::worldFromTracker;
    std::string_view name() const override { return name_; }
    std::string_view description() const override { return description_; }
    double duration() const override { return duration_; }
    std::vector<model::Object> scene() const override { return scene_; }
    // One hand: every hand index is hand 0.
    model::Pose worldFromTracker(double t, int hand) const override;
    model::JointAngles angles(double t, int hand) const override;
    model::Side side(int /*hand*/) const override { return side_; }
    model::HandGeometry handGeometry(int /*hand*/) const override {
        return model::HandGeometry::defaults(palm_sensors_, side_);
    }

private:
    double local(double t) const;
};

} // namespace handd::sim
