// Reading what a real handd run published (--record-frames) and measuring it like the paper.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "handd/v1/handd.pb.h"

namespace handd::testing {

// Plain vector arithmetic: the tests see the frames only, never the model's own types.
struct V3 {
    double x = 0.0, y = 0.0, z = 0.0;
};
inline V3 operator+(V3 a, V3 b) {
    return {a.x + b.x, a.y + b.y, a.z + b.z};
}
inline V3 operator-(V3 a, V3 b) {
    return {a.x - b.x, a.y - b.y, a.z - b.z};
}
inline V3 operator*(double k, V3 a) {
    return {k * a.x, k * a.y, k * a.z};
}
inline double dot(V3 a, V3 b) {
    return a.x * b.x + a.y * b.y + a.z * b.z;
}
inline V3 cross(V3 a, V3 b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline double norm(V3 a) {
    return std::sqrt(dot(a, a));
}
inline V3 unit(V3 a) {
    return (1.0 / norm(a)) * a;
}
inline V3 of(const v1::Vec3& v) {
    return {v.x(), v.y(), v.z()};
}
// The mirror in the world's x = 0 plane, of a point and of an axial vector (a rotation's).
inline V3 mirroredPoint(V3 a) {
    return {-a.x, a.y, a.z};
}
inline V3 mirroredAxial(V3 a) {
    return {a.x, -a.y, -a.z};
}

// The rotation taking orientation `from` to `to` (world frame) as an Euler vector.
V3 turned(const v1::Quat& from, const v1::Quat& to);
// A world point in the frame of a pose (its inverse applied), and a vector rotated by q.
V3 inFrame(const v1::Pose& pose, V3 world_point);
V3 rotated(const v1::Quat& q, V3 v);

// The frames of a --record-frames file, in order.
std::vector<v1::Frame> readFrames(const std::string& path);

// The frame without what the corrected posture shows (every hand's): its angles and bones, the
// OpenXR joints taken from them, the sensors' displayed centres. What the old recordings'
// replays compare exactly, the posture aside.
v1::Frame withoutCorrectedPosture(v1::Frame frame);

// The frame with its palm and long-finger metacarpal OpenXR joints as handd made them before
// they followed XR_EXT_hand_tracking's conventions (messages/openxr_joints.cpp, audit F3): the
// wrist's axes, the palm halfway from wrist to middle knuckle, each metacarpal a fifth of the
// way to its knuckle, from the frame's own corrected wrist and knuckles. What the recordings
// made before then hold (bit for bit: the same arithmetic on the same doubles).
v1::Frame withOpenXrJointsOfBefore(v1::Frame frame);

// handd with `args`, stdout and stderr to `log`; its exit status (-1 if it did not exit).
int runHandd(const std::string& args, const std::string& log);
std::string slurp(const std::string& path);

bool touching(const v1::SensorFrame& s);

// A span of frames [begin, end) in which two sensors both touch (a pinch's grip).
struct Window {
    std::size_t begin = 0, end = 0;
};
// Every maximal window of at least `min_frames` frames where sensors a and b both touch.
std::vector<Window> grips(const std::vector<v1::Frame>& frames, int a, int b,
                          std::size_t min_frames);

// Rolling without slip between tips a and b over a window: each frame turns the object by
// axis x (t_a - t_b) / 2R, with axis the unit b-to-a direction and t the tips' measured motions
// along their surfaces (the planes of the previous frame's normals). This is that sum times R.
V3 noSlipRolled(const std::vector<v1::Frame>& frames, Window w, int a, int b);

} // namespace handd::testing
