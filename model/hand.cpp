// Hand geometry defaults (adult right hand, ~19 cm) and allocation-free forward kinematics.
#include "model/hand.hpp"

#include <bit>
#include <cmath>

#include <algorithm>

namespace handd::model {

namespace {

const Vec3 kAxisX{1.0, 0.0, 0.0};
const Vec3 kAxisZ{0.0, 0.0, 1.0};

// A long finger: base frame aligned with the wrist frame, so flexion curls towards +z.
FingerGeometry longFinger(const Vec3& mcp, double l0, double l1, double l2, bool lateral) {
    FingerGeometry g;
    g.wrist_from_base = Pose{mcp, Quat{1.0, 0.0, 0.0, 0.0}};
    g.segment_length = {l0, l1, l2};
    g.limits[kAbduction] = {-0.35, 0.35};
    g.limits[kFlex0] = {-0.35, 1.57};
    g.limits[kFlex1] = {0.0, 1.92};
    g.limits[kFlex2] = {0.0, 1.40};
    g.lateral_opening = lateral;
    return g;
}

// The thumb: local y points radially-distally (slightly palmar); local z, the direction
// positive flexion curls towards, points palmar and ulnar so the thumb closes across the palm.
FingerGeometry thumb() {
    const Vec3 y = glm::normalize(Vec3{0.60, 0.78, 0.18});
    const Vec3 w{-0.6, 0.0, 0.8};
    const Vec3 z = glm::normalize(w - glm::dot(w, y) * y);
    const Vec3 x = glm::cross(y, z);
    FingerGeometry g;
    g.wrist_from_base =
        Pose{Vec3{0.022, 0.020, 0.010}, glm::normalize(glm::quat_cast(Mat3{x, y, z}))};
    g.segment_length = {0.045, 0.032, 0.027};
    g.limits[kAbduction] = {-0.30, 1.00};
    g.limits[kFlex0] = {-0.50, 1.20};
    g.limits[kFlex1] = {-0.20, 1.00};
    g.limits[kFlex2] = {-0.20, 1.40};
    g.lateral_opening = true;
    return g;
}

// cos and sin of half an angle: what a joint's rotation is made of.
struct PlainTurns {
    HalfTurn operator()(int /*joint*/, double angle) const {
        return HalfTurn{std::cos(0.5 * angle), std::sin(0.5 * angle)};
    }
};

// q * (rotation about local x by the angle of `t`): the product written out, since the
// chain does little else and the general product and angleAxis cost twice as much.
Quat turnAboutX(const Quat& q, const HalfTurn& t) {
    const double c = t.c;
    const double s = t.s;
    return Quat{q.w * c - q.x * s, q.x * c + q.w * s, q.y * c + q.z * s, q.z * c - q.y * s};
}

// The local +y axis of a unit quaternion's frame (its rotation matrix's second column).
Vec3 localY(const Quat& q) {
    return Vec3{2.0 * (q.x * q.y - q.w * q.z), 1.0 - 2.0 * (q.x * q.x + q.z * q.z),
                2.0 * (q.y * q.z + q.w * q.x)};
}

// Segments k = from.. of finger `finger`: `frame` is segment from's frame at its proximal
// joint (flexion applied); each segment's end is the next one's joint.
template <typename Turns>
void chainFrom(const FingerGeometry& g, int finger, const double* a, Pose frame, int from,
               std::array<Pose, kSegmentsPerFinger + 1>& frames, Turns&& turns) {
    frames[from] = frame;
    for (int k = from; k < kSegmentsPerFinger; ++k) {
        frame.position += g.segment_length[k] * localY(frame.orientation);
        if (k + 1 < kSegmentsPerFinger) {
            const int slot = kFlex0 + k + 1;
            frame.orientation =
                turnAboutX(frame.orientation, turns(jointIndex(finger, slot), a[slot]));
        }
        frames[k + 1] = frame;
    }
}

// glm::angleAxis(abduction_sense * a, z) for the finger's abduction, its sin and cos from
// `turns`.
template <typename Turns>
Pose abductionTurn(int finger, double abduction_sense, const double* a, Turns&& turns) {
    const HalfTurn ab = turns(jointIndex(finger, kAbduction), abduction_sense * a[kAbduction]);
    return Pose{Vec3{0.0}, Quat{ab.c, kAxisZ * ab.s}};
}

// The finger's frames from its base frame turned by the abduction.
template <typename Turns>
void chainAbducted(const FingerGeometry& g, int finger, const double* a, Pose frame,
                   std::array<Pose, kSegmentsPerFinger + 1>& frames, Turns&& turns) {
    frame.orientation = turnAboutX(frame.orientation, turns(jointIndex(finger, kFlex0), a[kFlex0]));
    chainFrom(g, finger, a, frame, 0, frames, turns);
}

// Frames of one finger from its geometry and its four angles (world_from_wrist applied).
template <typename Turns>
void chain(const FingerGeometry& g, int finger, double abduction_sense,
           const Pose& world_from_wrist, const double* a,
           std::array<Pose, kSegmentsPerFinger + 1>& frames, Turns&& turns) {
    chainAbducted(g, finger, a,
                  world_from_wrist * g.wrist_from_base *
                      abductionTurn(finger, abduction_sense, a, turns),
                  frames, turns);
}

} // namespace

static HandGeometry rightDefaults(bool palm_sensors);

Vec3 mirrored(const Vec3& v) {
    return Vec3{-v.x, v.y, v.z};
}

// M R M for M = diag(-1, 1, 1): the quaternion (w, x, y, z) becomes (w, x, -y, -z).
Pose mirrored(const Pose& pose) {
    const Quat& q = pose.orientation;
    return Pose{mirrored(pose.position), Quat{q.w, q.x, -q.y, -q.z}};
}

HandGeometry onSide(const HandGeometry& hand, Side side) {
    if (hand.side == side) {
        return hand;
    }
    HandGeometry out = hand;
    out.side = side;
    for (FingerGeometry& g : out.fingers) {
        g.wrist_from_base = mirrored(g.wrist_from_base);
    }
    out.tracker_from_wrist = mirrored(hand.tracker_from_wrist);
    for (int s = 0; s < out.sensor_count; ++s) {
        out.sensors[s].wrist_position = mirrored(out.sensors[s].wrist_position);
    }
    return out;
}

HandGeometry HandGeometry::defaults(bool palm_sensors, Side side) {
    return onSide(rightDefaults(palm_sensors), side);
}

// The right hand of docs/model-hand.md; a left one is its mirror image.
static HandGeometry rightDefaults(bool palm_sensors) {
    HandGeometry h;
    h.fingers[kThumb] = thumb();
    h.fingers[kIndex] = longFinger({0.025, 0.095, 0.0}, 0.045, 0.025, 0.020, true);
    h.fingers[kMiddle] = longFinger({0.005, 0.100, 0.0}, 0.050, 0.030, 0.022, false);
    h.fingers[kRing] = longFinger({-0.015, 0.095, 0.0}, 0.047, 0.028, 0.021, false);
    h.fingers[kLittle] = longFinger({-0.033, 0.085, 0.0}, 0.037, 0.020, 0.019, true);
    // Identity: the tracker's sensor is taken to sit at the wrist centre until calibrated.
    h.tracker_from_wrist = Pose{};
    for (int f = 0; f < kFingers; ++f) {
        for (int k = 0; k < kSensorsPerFinger; ++k) {
            SensorSpec& s = h.sensors[fingerSensorIndex(f, k)];
            s.finger = f;
            s.segment = k;
            s.radius = 0.008;
        }
    }
    h.sensor_count = kFingerSensors;
    if (palm_sensors) {
        // Centre of the palm, under the index and little MCPs, thenar and hypothenar.
        const std::array<Vec3, kMaxPalmSensors> palm{
            Vec3{0.000, 0.060, 0.010}, Vec3{0.020, 0.080, 0.010}, Vec3{-0.022, 0.075, 0.010},
            Vec3{0.018, 0.035, 0.012}, Vec3{-0.020, 0.035, 0.012}};
        for (const Vec3& p : palm) {
            SensorSpec& s = h.sensors[h.sensor_count++];
            s.finger = -1;
            s.segment = 0;
            s.wrist_position = p;
            s.radius = 0.008;
        }
    }
    return h;
}

JointAngles clampToLimits(const HandGeometry& hand, const JointAngles& angles) {
    JointAngles out = angles;
    for (int f = 0; f < kFingers; ++f) {
        for (int j = 0; j < kJointsPerFinger; ++j) {
            const JointLimit& l = hand.fingers[f].limits[j];
            double& a = out[jointIndex(f, j)];
            a = std::clamp(a, l.lower, l.upper);
        }
    }
    return out;
}

void fingerKinematics(const HandGeometry& hand, const Pose& world_from_wrist,
                      const JointAngles& angles, int finger,
                      std::array<Pose, kSegmentsPerFinger + 1>& frames) {
    chain(hand.fingers[finger], finger, abductionSense(hand.side), world_from_wrist,
          &angles[jointIndex(finger, 0)], frames, PlainTurns{});
}

namespace {

template <typename Turns>
void fingerAfter(const HandGeometry& hand, const JointAngles& angles, int finger, int flex,
                 std::array<Pose, kSegmentsPerFinger + 1>& frames, Turns&& turns) {
    const double* a = &angles[jointIndex(finger, 0)];
    // The same operations as chain()'s from segment flex on, so the frames are bit for bit
    // those of the whole chain: segment flex's joint is where segment flex - 1 ends.
    const Pose frame{frames[flex].position,
                     turnAboutX(frames[flex - 1].orientation,
                                turns(jointIndex(finger, kFlex0 + flex), a[kFlex0 + flex]))};
    chainFrom(hand.fingers[finger], finger, a, frame, flex, frames, turns);
}

// A cache's turns for the posture correction's chains: a type of their own, so that the
// measured posture's chains (forwardKinematics() with the cache itself) stay inlined there.
struct PassTurns {
    JointTurnCache& cache;
    HalfTurn operator()(int joint, double angle) const { return cache(joint, angle); }
};

} // namespace

void fingerKinematicsAfter(const HandGeometry& hand, const JointAngles& angles, int finger,
                           int flex, std::array<Pose, kSegmentsPerFinger + 1>& frames) {
    fingerAfter(hand, angles, finger, flex, frames, PlainTurns{});
}

FingerRoot::FingerRoot(const HandGeometry& hand, const Pose& world_from_wrist, int finger)
    : world_from_base_(world_from_wrist * hand.fingers[finger].wrist_from_base) {}

const Pose& FingerRoot::abducted(const HandGeometry& hand, int finger, const double* a,
                                 JointTurnCache& turns) {
    const auto bits = std::bit_cast<std::uint64_t>(a[kAbduction]);
    if (!known_ || bits != angle_bits_) {
        abducted_ = world_from_base_ *
                    abductionTurn(finger, abductionSense(hand.side), a, PassTurns{turns});
        angle_bits_ = bits;
        known_ = true;
    }
    return abducted_;
}

void fingerKinematics(const HandGeometry& hand, FingerRoot& root, const JointAngles& angles,
                      int finger, std::array<Pose, kSegmentsPerFinger + 1>& frames,
                      JointTurnCache& turns) {
    const double* a = &angles[jointIndex(finger, 0)];
    chainAbducted(hand.fingers[finger], finger, a, root.abducted(hand, finger, a, turns), frames,
                  PassTurns{turns});
}

void fingerKinematicsAfter(const HandGeometry& hand, const JointAngles& angles, int finger,
                           int flex, std::array<Pose, kSegmentsPerFinger + 1>& frames,
                           JointTurnCache& turns) {
    fingerAfter(hand, angles, finger, flex, frames, PassTurns{turns});
}

HalfTurn JointTurnCache::operator()(int joint, double angle) {
    const auto j = static_cast<std::size_t>(joint);
    // Compared bit for bit: -0 and +0 have sines of their own sign.
    const auto bits = std::bit_cast<std::uint64_t>(angle);
    if (!known_[j] || bits_[j] != bits) {
        turn_[j] = PlainTurns{}(joint, angle);
        bits_[j] = bits;
        known_[j] = true;
    }
    return turn_[j];
}

namespace {

void sensorCentres(const HandGeometry& hand, const Pose& world_from_wrist, HandPose& out) {
    for (int s = 0; s < hand.sensor_count; ++s) {
        const SensorSpec& spec = hand.sensors[s];
        out.sensor_centre[s] = spec.finger < 0 ? world_from_wrist.apply(spec.wrist_position)
                                               : out.bone[spec.finger][spec.segment + 1].position;
    }
}

} // namespace

void forwardKinematics(const HandGeometry& hand, const Pose& world_from_wrist,
                       const JointAngles& angles, HandPose& out) {
    out.world_from_wrist = world_from_wrist;
    for (int f = 0; f < kFingers; ++f) {
        chain(hand.fingers[f], f, abductionSense(hand.side), world_from_wrist,
              &angles[jointIndex(f, 0)], out.bone[f], PlainTurns{});
    }
    sensorCentres(hand, world_from_wrist, out);
}

// The same with the cache, each finger's chain from its root: root.abducted() is chain()'s
// world_from_wrist * wrist_from_base * abductionTurn(), the same products in the same order.
void forwardKinematics(const HandGeometry& hand, const Pose& world_from_wrist,
                       const JointAngles& angles, HandPose& out, JointTurnCache& turns,
                       FingerRoots& roots) {
    out.world_from_wrist = world_from_wrist;
    for (int f = 0; f < kFingers; ++f) {
        const double* a = &angles[jointIndex(f, 0)];
        FingerRoot& root = roots[static_cast<std::size_t>(f)];
        root = FingerRoot(hand, world_from_wrist, f);
        chainAbducted(hand.fingers[f], f, a, root.abducted(hand, f, a, turns), out.bone[f], turns);
    }
    sensorCentres(hand, world_from_wrist, out);
}

Vec3 sensorCentre(const HandGeometry& hand, const Pose& world_from_wrist, const JointAngles& angles,
                  int sensor) {
    const SensorSpec& spec = hand.sensors[sensor];
    if (spec.finger < 0) {
        return world_from_wrist.apply(spec.wrist_position);
    }
    std::array<Pose, kSegmentsPerFinger + 1> frames;
    fingerKinematics(hand, world_from_wrist, angles, spec.finger, frames);
    return frames[spec.segment + 1].position;
}

} // namespace handd::model
