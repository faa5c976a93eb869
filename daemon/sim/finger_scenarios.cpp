// The finger scripts: the index pressing boxes, and the pinch that rolls what it holds.
#include "daemon/sim/finger_scenarios.hpp"

#include "daemon/sim/pinch.hpp"
#include "daemon/sim/placement.hpp"

namespace handd::sim {

using model::Vec3;

namespace {

constexpr int kTip = model::fingerSensorIndex(model::kIndex, 2);
const std::size_t kMcp = static_cast<std::size_t>(model::jointIndex(model::kIndex, model::kFlex0));
const std::size_t kAbd =
    static_cast<std::size_t>(model::jointIndex(model::kIndex, model::kAbduction));

model::JointAngles only(std::size_t joint) {
    model::JointAngles a{};
    a[joint] = 1.0;
    return a;
}

// Where the index tip touches a face in front of it: the posture, the tip's centre, the
// direction flexing the MCP moves it (into the face), and the direction abduction moves it
// (along the face, which orients the boxes).
struct Touch {
    model::JointAngles angles{};
    Vec3 at{0.0};
    Vec3 motion{0.0};
    Vec3 sideways{0.0};
    double r = 0.0;
};

Touch indexTouch(const model::HandGeometry& hand, double mcp) {
    Touch t;
    t.angles = restPosture(hand);
    t.angles[kMcp] = mcp;
    t.at = sensorInWrist(hand, t.angles, kTip);
    model::JointAngles ahead = t.angles;
    ahead[kMcp] += 1e-4;
    t.motion = glm::normalize(sensorInWrist(hand, ahead, kTip) - t.at);
    model::JointAngles aside = t.angles;
    aside[kAbd] += 1e-4;
    const Vec3 side = sensorInWrist(hand, aside, kTip) - t.at;
    t.sideways = glm::normalize(side - glm::dot(side, t.motion) * t.motion);
    t.r = hand.sensors[static_cast<std::size_t>(kTip)].radius;
    return t;
}

// A box whose face (local -z) the tip of `touch` just touches, `offset` along that face.
model::Object faceBox(int id, const Touch& touch, const Vec3& half, const Vec3& offset) {
    model::Object box;
    box.id = id;
    box.shape.kind = model::ShapeKind::Box;
    box.shape.half_extents = half;
    box.world_from_object = model::Pose{touch.at + touch.motion * (touch.r + half.z) + offset,
                                        frameFromAxes(touch.sideways, -touch.motion)};
    return box;
}

} // namespace

std::unique_ptr<ScriptedScenario> pressRelease() {
    const model::HandGeometry hand = model::HandGeometry::defaults();
    auto s = std::make_unique<ScriptedScenario>();
    s->name_ = "press-release";
    s->description_ = "The index presses a box, which slides away along the normal, then "
                      "withdraws: the box is never pulled back";
    const Touch touch = indexTouch(hand, 0.55);
    s->base_angles = touch.angles;
    s->base_angles[kMcp] = 0.3;
    s->scene_.push_back(faceBox(1, touch, Vec3(0.03), Vec3(0.0)));
    s->tracks.push_back({only(kMcp), {{0.0, 0.0}, {1.5, 0.45}, {2.0, 0.45}, {3.2, 0.0}}});
    s->duration_ = 4.0;
    return s;
}

// The tip presses on the seam between two boxes side by side, so it touches both: both are
// pushed away along their common normal, and the displayed tip stays out of both.
std::unique_ptr<ScriptedScenario> pressTwoBoxes() {
    const model::HandGeometry hand = model::HandGeometry::defaults();
    auto s = std::make_unique<ScriptedScenario>();
    s->name_ = "press-two-boxes";
    s->description_ = "The index presses on the seam of two boxes side by side: it is kept out "
                      "of both and pushes both";
    const Touch touch = indexTouch(hand, 0.55);
    s->base_angles = touch.angles;
    s->base_angles[kMcp] = 0.3;
    const Vec3 half(0.02, 0.03, 0.03);
    s->scene_.push_back(faceBox(1, touch, half, -half.x * touch.sideways));
    s->scene_.push_back(faceBox(2, touch, half, half.x * touch.sideways));
    s->tracks.push_back({only(kMcp), {{0.0, 0.0}, {1.5, 0.4}, {2.0, 0.4}, {3.2, 0.0}}});
    s->duration_ = 4.0;
    return s;
}

// Squeeze, roll one way, let go, come back, grip again, roll again: the pinch of Fig. 12/13.
// The tips travel 10 mm each way, a no-slip turn of 0.4 rad for the 25 mm sphere; they move
// on straight lines, so they come out of a turning object by about travel² / 2(R + r) (1.5 mm
// for the sphere), and each squeezes 3 mm in so that the grip holds to the end of the roll.
std::unique_ptr<ScriptedScenario> pinchAndRoll(const Pinch& pinch) {
    auto s = std::make_unique<ScriptedScenario>();
    s->base_angles = pinch.angles;
    const PinchMotion m;
    const double open = m.open;
    const double squeeze = m.squeeze;
    const double travel = m.travel;
    s->tracks.push_back({pinch.open,
                         {{0.0, open},
                          {0.8, squeeze},
                          {2.6, squeeze},
                          {3.2, open},
                          {4.2, open},
                          {4.8, squeeze},
                          {6.6, squeeze},
                          {7.2, open}}});
    s->tracks.push_back({pinch.roll,
                         {{0.0, 0.0},
                          {1.2, 0.0},
                          {2.4, travel},
                          {3.3, travel},
                          {4.1, 0.0},
                          {5.2, 0.0},
                          {6.4, travel},
                          {7.3, travel},
                          {8.0, 0.0}}});
    s->duration_ = 8.5;
    return s;
}

} // namespace handd::sim
