// Names of joints and frames, from the hand model's and OpenXR's orders.
#include "clients/dds/bridge/names.hpp"

#include <cctype>

namespace handd::dds {

namespace {

constexpr std::array<const char*, 5> kFingers = {"thumb", "index", "middle", "ring", "little"};
constexpr std::array<const char*, 4> kFingerJoints = {"abduction", "flex0", "flex1", "flex2"};

// HAND_JOINT_INDEX_TIP -> index_tip.
std::string openxrName(int k) {
    std::string name = v1::HandJoint_Name(static_cast<v1::HandJoint>(k + 1));
    constexpr std::string_view kPrefix = "HAND_JOINT_";
    if (name.starts_with(kPrefix))
        name.erase(0, kPrefix.size());
    for (char& c : name)
        c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return name;
}

} // namespace

int sideIndex(v1::HandSide side) {
    return side == v1::HAND_SIDE_LEFT ? 1 : 0;
}

const char* sideName(int side_index) {
    return side_index == 1 ? "left" : "right";
}

Names::Names(std::string prefix, std::string world_frame)
    : prefix_(std::move(prefix))
    , world_(std::move(world_frame))
    , objects_ns_(prefix_ + "objects") {
    for (int s = 0; s < kSides; ++s) {
        const std::string side = prefix_ + sideName(s) + "_";
        for (int j = 0; j < kJoints; ++j)
            joints_[s][j] = side + kFingers[j / 4] + "_" + kFingerJoints[j % 4];
        for (int k = 0; k < kOpenXrJoints; ++k)
            openxr_[s][k] = side + "xr_" + openxrName(k);
        wrists_[s] = side + "wrist";
        bones_ns_[s] = side + "bones";
        sensors_ns_[s] = side + "sensors";
    }
}

const std::string& Names::object(std::int32_t id) {
    auto it = objects_.find(id);
    if (it == objects_.end())
        it = objects_.emplace(id, prefix_ + "object_" + std::to_string(id)).first;
    return it->second;
}

void Names::pruneObjects(const std::function<bool(std::int32_t)>& keep) {
    std::erase_if(objects_, [&](const auto& entry) { return !keep(entry.first); });
}

} // namespace handd::dds
