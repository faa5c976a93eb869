// The joint names, frame ids and marker namespaces of one handd-dds (prefix, sides, objects).
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <unordered_map>

#include "handd/v1/handd.pb.h"

namespace handd::dds {

inline constexpr int kJoints = 20;       // per hand, finger-major (HandModel)
inline constexpr int kOpenXrJoints = 26; // HandJoint PALM..LITTLE_TIP
inline constexpr int kSides = 2;         // right, left
// The most sensors of a hand put into a sample: a model lists a few dozen; a frame listing
// more is cut there rather than sized by the wire.
inline constexpr int kMaxSensors = 1024;

// 0 for a right hand (and an unspecified one, a daemon before sides), 1 for a left one.
int sideIndex(v1::HandSide side);
const char* sideName(int side_index); // "right", "left"

// Every name built once: the messages point into these strings, so a tick allocates none.
class Names {
public:
    Names(std::string prefix, std::string world_frame);

    const std::string& world() const { return world_; }
    // "<prefix><side>_<finger>_<joint>", e.g. handd_right_index_flex0.
    const std::string& joint(int side, int j) const { return joints_[side][j]; }
    // "<prefix><side>_wrist": the wrist frame (HandState.world_from_wrist).
    const std::string& wrist(int side) const { return wrists_[side]; }
    // "<prefix><side>_xr_<joint>", e.g. handd_right_xr_index_tip (OpenXR's order).
    const std::string& openxr(int side, int k) const { return openxr_[side][k]; }
    // "<prefix><side>_bones", "<prefix><side>_sensors", "<prefix>objects": marker namespaces.
    const std::string& bonesNs(int side) const { return bones_ns_[side]; }
    const std::string& sensorsNs(int side) const { return sensors_ns_[side]; }
    const std::string& objectsNs() const { return objects_ns_; }
    // "<prefix>object_<id>"; kept, so that the reference stays valid until the names are
    // pruned (pruneObjects).
    const std::string& object(std::int32_t id);
    // Drops the names of the objects `keep` refuses (on a scene change: the ids the new scene
    // lacks), so that scenes of ever new ids do not grow the cache without bound.
    void pruneObjects(const std::function<bool(std::int32_t)>& keep);
    std::size_t objectNames() const { return objects_.size(); }

private:
    std::string prefix_, world_;
    std::array<std::array<std::string, kJoints>, kSides> joints_;
    std::array<std::string, kSides> wrists_, bones_ns_, sensors_ns_;
    std::array<std::array<std::string, kOpenXrJoints>, kSides> openxr_;
    std::string objects_ns_;
    std::unordered_map<std::int32_t, std::string> objects_;
};

} // namespace handd::dds
