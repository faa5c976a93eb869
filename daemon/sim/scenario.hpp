// Scripted hand motions from the paper's experiments, each with the scene it plays in.
#pragma once

#include <memory>
#include <span>
#include <string_view>
#include <vector>

#include "model/model.hpp"

namespace handd::sim {

// A deterministic script: the measured hand, or both hands, at any time t >= 0 (seconds), and
// their scene. A one-hand scenario drives hand 0; a two-hand one drives hands 0 and 1 against
// the one scene, hand 0 the right and hand 1 the left as scripted (mirror() swaps them: hand 0
// stays the right). Whoever plays it steps handCount() hands, hand h from hand h's inputs
// (docs/model.md, "Scenarios").
class Scenario {
public:
    virtual ~Scenario() = default;
    virtual std::string_view name() const = 0;
    virtual std::string_view description() const = 0;
    virtual double duration() const = 0;                  // s; looping scripts repeat after it
    virtual std::vector<model::Object> scene() const = 0; // objects at t = 0
    virtual int handCount() const { return 1; }           // 1 or 2 (model::kMaxHands)
    // Hand h's measured inputs, h in [0, handCount()).
    virtual model::Pose worldFromTracker(double t, int hand) const = 0;
    virtual model::JointAngles angles(double t, int hand) const = 0; // calibrated, radians
    virtual model::Side side(int /*hand*/) const { return model::Side::Right; }
    // Hand h's geometry: the default hand on its side, with palm sensors when the scenario
    // needs them (a model that plays it must use these sensors).
    virtual model::HandGeometry handGeometry(int hand) const {
        return model::HandGeometry::defaults(false, side(hand));
    }

    // The one-hand forms: hand 0.
    model::Pose worldFromTracker(double t) const { return worldFromTracker(t, 0); }
    model::JointAngles angles(double t) const { return angles(t, 0); }
    model::Side side() const { return side(0); }
    model::HandGeometry hand() const { return handGeometry(0); }
};

// Names: see scenarioNames() (docs/model.md lists them). nullptr when unknown.
std::span<const std::string_view> scenarioNames();
std::unique_ptr<Scenario> makeScenario(std::string_view name);
// The scenario for a hand: the right-handed one, or its mirror image for the left hand (a
// two-hand scenario mirrored has its roles swapped, hand 0 still the right).
std::unique_ptr<Scenario> makeScenario(std::string_view name, model::Side side);

} // namespace handd::sim
