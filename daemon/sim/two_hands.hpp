// Scenarios of two hands on one scene: a hand-over, a box carried between the palms, a roll.
#pragma once

#include <array>
#include <memory>
#include <string>

#include "daemon/sim/scenario.hpp"

namespace handd::sim {

// Two one-hand scripts on one scene: hands_[0] plays hand 0 (the right), hands_[1] hand 1 (the
// left, usually a right-handed script mirrored). Each part's own scene is not used.
class TwoHandScenario final : public Scenario {
public:
    std::string name_;
    std::string description_;
    double duration_ = 1.0;
    std::vector<model::Object> scene_;
    std::array<std::unique_ptr<Scenario>, 2> hands_;

    using Scenario::angles;
    using Scenario::side;
    using Scenario::worldFromTracker;
    std::string_view name() const override { return name_; }
    std::string_view description() const override { return description_; }
    double duration() const override { return duration_; }
    std::vector<model::Object> scene() const override { return scene_; }
    int handCount() const override { return 2; }
    model::Pose worldFromTracker(double t, int hand) const override {
        return part(hand).worldFromTracker(t, 0);
    }
    model::JointAngles angles(double t, int hand) const override { return part(hand).angles(t, 0); }
    model::Side side(int hand) const override { return part(hand).side(0); }
    model::HandGeometry handGeometry(int hand) const override { return part(hand).handGeometry(0); }

private:
    const Scenario& part(int hand) const { return *hands_[hand == 1 ? 1 : 0]; }
};

// The right hand pinches a sphere securely, brings it to the left, which pinches it too and
// takes it the tick the right lets go; the left carries it away and lets it go.
std::unique_ptr<Scenario> handOver();
// Two palms squeeze a box, lift it 12 cm, open, and leave it where it is.
std::unique_ptr<Scenario> boxCarry();
// The left's pinch holds a sphere at the poles of an axis; the right's pinch rolls it about
// that axis as in roll-sphere, twice.
std::unique_ptr<Scenario> rollHeld();

} // namespace handd::sim
