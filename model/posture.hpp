// Joint-space hand posture correction of §5: lateral opening, unfold, fold, base to tip.
#pragma once

#include <span>

#include "model/contact.hpp"
#include "model/hand.hpp"

namespace handd::model {

// What the correction needs to know of each sensor after this tick's automaton.
struct PostureTarget {
    SensorState state = SensorState::Free;
    int object = -1;            // attached object (the primary contact's), -1 when FREE
    Vec3 corrected_centre{0.0}; // c̄' of the primary contact (exact corrected location)
    // Further objects the sensor is attached to; it is corrected out of all of them.
    std::array<int, kMaxContactsPerSensor - 1> also{};
    int also_count = 0;
};

struct PostureOutcome {
    std::array<bool, kMaxSensors> limit_reached{}; // a joint limit stopped this sensor's fix
    // penetration(): its corrected centre's depth, where the pass already took it
    std::array<double, kMaxSensors> penetration{};
    std::array<bool, kMaxSensors> penetration_known{};
};

// Starts from `measured` and writes the corrected angles. Only finger sensors drive it;
// palm sensors have no joint. targets.size() == hand.sensor_count.
void correctPosture(const HandGeometry& hand, const Pose& world_from_wrist,
                    const JointAngles& measured, std::span<const Object> objects,
                    std::span<const PostureTarget> targets, double tolerance,
                    JointAngles& corrected, PostureOutcome& outcome,
                    std::span<const double> bounds = {});
// The same over the objects `scene` visits (the step's broad phase).
void correctPostureIn(const HandGeometry& hand, const Pose& world_from_wrist,
                      const JointAngles& measured, const SceneView& scene,
                      std::span<const PostureTarget> targets, double tolerance,
                      JointAngles& corrected, PostureOutcome& outcome);

// The same from the measured posture's kinematics (forwardKinematics() of `measured` from
// measured_pose.world_from_wrist), also writing the corrected posture's: bit for bit what
// forwardKinematics() gives for `corrected`. `measured_turns`, when given, is the cache that
// forwardKinematics() made the measured posture with: the pass starts from its sines and cosines;
// `measured_roots`, when given, the fingers' roots it left: the pass starts from those products.
// `measured_depth`, when given, holds each sensor's penetrationIn() at its measured centre
// (measured_pose.sensor_centre) into `scene` as it stands: those are not taken again.
void correctPostureFrom(const HandGeometry& hand, const HandPose& measured_pose,
                        const JointAngles& measured, const SceneView& scene,
                        std::span<const PostureTarget> targets, double tolerance,
                        JointAngles& corrected, HandPose& corrected_pose, PostureOutcome& outcome,
                        const JointTurnCache* measured_turns = nullptr,
                        const FingerRoots* measured_roots = nullptr,
                        std::span<const double> measured_depth = {});

// Penetration depth of a sphere at `centre` with `radius` into the deepest object, >= 0.
// `bounds`, when given, holds each object's boundingRadius() (see deepestPenetrated).
double penetration(std::span<const Object> objects, const Vec3& centre, double radius,
                   std::span<const double> bounds = {});
double penetrationIn(const SceneView& scene, const Vec3& centre, double radius);

} // namespace handd::model
