// Hand geometry (constant model data), its anthropometric defaults and forward kinematics.
#pragma once

#include "model/types.hpp"

namespace handd::model {

struct JointLimit {
    double lower = 0.0;
    double upper = 0.0;
};

// One finger: the frame of its first joint in the wrist frame, its three segments and limits.
// Chain: at the base, rotate about local z by the abduction angle, then about local x by
// flex0; segment 0 runs along local y; at its end rotate about x by flex1, and so on.
// Positive flexion curls the finger towards the palm (+z of the wrist frame).
struct FingerGeometry {
    Pose wrist_from_base;
    std::array<double, kSegmentsPerFinger> segment_length{};
    std::array<JointLimit, kJointsPerFinger> limits{};
    bool lateral_opening = false; // may the posture correction use the abduction joint
};

// A virtual contact sensor: a sphere at the end of a finger segment, or fixed on the palm.
struct SensorSpec {
    int finger = -1;          // -1: palm sensor
    int segment = 0;          // 0 proximal, 1 middle, 2 distal (centre at the tip)
    Vec3 wrist_position{0.0}; // palm sensors only
    double radius = 0.008;
};

// Wrist frame: origin at the wrist centre, +y distal (towards the fingertips), +z palmar
// (out of the palm), +x radial (towards the thumb) for a right hand; a left hand mirrors x,
// so its +x is ulnar and the frame stays right-handed. A left hand is the mirror image of a
// right one in the wrist's x = 0 plane: base positions and palm sensors mirrored, base frames
// conjugated by the mirror, and the abduction joints turning the other way about their z so
// that one set of (anatomical) joint angles gives mirror-image postures.
struct HandGeometry {
    std::array<FingerGeometry, kFingers> fingers{};
    Pose tracker_from_wrist; // fixed offset from the tracker's sensor to the wrist
    std::array<SensorSpec, kMaxSensors> sensors{};
    int sensor_count = 0;
    Side side = Side::Right;

    // Adult hand of about 19 cm (documented in docs/model.md). Finger sensors are
    // 0..14, three per finger in finger order; palm sensors, if asked, follow.
    static HandGeometry defaults(bool palm_sensors = false, Side side = Side::Right);
};

// The same hand on `side`: unchanged when it is already there, else its mirror image.
HandGeometry onSide(const HandGeometry& hand, Side side);

// The mirror in a frame's x = 0 plane, of a point and of a rigid transform (M T M, a proper
// rotation again). Mirroring world and hand together mirrors everything the model computes.
Vec3 mirrored(const Vec3& v);
Pose mirrored(const Pose& pose);

// +1 for a right hand, -1 for a left: the sense of abduction about the base frame's z.
inline double abductionSense(Side side) {
    return side == Side::Left ? -1.0 : 1.0;
}

inline constexpr int fingerSensorIndex(int finger, int segment) {
    return finger * kSensorsPerFinger + segment;
}

// Clamp every joint to its limits.
JointAngles clampToLimits(const HandGeometry& hand, const JointAngles& angles);

// Forward kinematics of one posture, in world.
struct HandPose {
    Pose world_from_wrist;
    // bone[f][k], k = 0..2: frame of segment k at its proximal joint (y along the segment);
    // bone[f][3]: frame at the fingertip.
    std::array<std::array<Pose, kSegmentsPerFinger + 1>, kFingers> bone{};
    std::array<Vec3, kMaxSensors> sensor_centre{};
};

void forwardKinematics(const HandGeometry& hand, const Pose& world_from_wrist,
                       const JointAngles& angles, HandPose& out);

// cos and sin of half a joint's angle, what its rotation is made of.
struct HalfTurn {
    double c = 1.0;
    double s = 0.0;
};

// Each joint's HalfTurn for the angle it last had: a glove sample held over several ticks
// (a glove at 100 Hz, the step at 1 kHz) then needs no sin or cos. The same values as
// computed afresh, so the kinematics are the same bit for bit.
class JointTurnCache {
public:
    HalfTurn operator()(int joint, double angle);

private:
    std::array<std::uint64_t, kJoints> bits_{};
    std::array<HalfTurn, kJoints> turn_{};
    std::array<bool, kJoints> known_{};
};

// Frames of one finger only, for the posture correction's root finds.
void fingerKinematics(const HandGeometry& hand, const Pose& world_from_wrist,
                      const JointAngles& angles, int finger,
                      std::array<Pose, kSegmentsPerFinger + 1>& frames);

// The frames of one finger again after only its flexion joint `flex` (1 or 2: kFlex0 + flex)
// changed: frames[0, flex) and frames[flex].position stand, the rest follow, bit for bit as
// fingerKinematics would give them.
void fingerKinematicsAfter(const HandGeometry& hand, const JointAngles& angles, int finger,
                           int flex, std::array<Pose, kSegmentsPerFinger + 1>& frames);

// Where one finger's chain starts under one wrist pose: world_from_wrist · wrist_from_base, and
// that times the abduction's turn for the abduction angle it last had, as fingerKinematics()
// takes them (the same products, so the same bits). The posture correction recomputes a finger
// many times under one wrist pose, mostly with its abduction as it was.
class FingerRoot {
public:
    FingerRoot() = default;
    FingerRoot(const HandGeometry& hand, const Pose& world_from_wrist, int finger);
    const Pose& worldFromBase() const { return world_from_base_; }
    // The base frame turned by the abduction, for the finger's angles `a` (4, abduction first).
    const Pose& abducted(const HandGeometry& hand, int finger, const double* a,
                         JointTurnCache& turns);

private:
    Pose world_from_base_;
    Pose abducted_;
    std::uint64_t angle_bits_ = 0; // the abduction angle abducted_ was taken for
    bool known_ = false;
};

// Each finger's FingerRoot, for one wrist pose and posture.
using FingerRoots = std::array<FingerRoot, kFingers>;

// forwardKinematics(), the turns taken from (and kept in) `turns`, and each finger's root left in
// `roots` as its chain took it (the same products): the posture correction starts from them.
void forwardKinematics(const HandGeometry& hand, const Pose& world_from_wrist,
                       const JointAngles& angles, HandPose& out, JointTurnCache& turns,
                       FingerRoots& roots);

// The same two, the turns taken from (and kept in) `turns`: the posture correction recomputes
// a finger's chain after each joint it turns, and the joints it did not turn need no sin or cos.
// `root`: the finger's, for the wrist pose of the frames.
void fingerKinematics(const HandGeometry& hand, FingerRoot& root, const JointAngles& angles,
                      int finger, std::array<Pose, kSegmentsPerFinger + 1>& frames,
                      JointTurnCache& turns);
void fingerKinematicsAfter(const HandGeometry& hand, const JointAngles& angles, int finger,
                           int flex, std::array<Pose, kSegmentsPerFinger + 1>& frames,
                           JointTurnCache& turns);

// Centre of one sensor (any kind) for a given posture.
Vec3 sensorCentre(const HandGeometry& hand, const Pose& world_from_wrist, const JointAngles& angles,
                  int sensor);

} // namespace handd::model
