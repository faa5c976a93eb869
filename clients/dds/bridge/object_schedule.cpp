// The object topics' schedules: changes first, then the round robin that refreshes the rest.
#include "clients/dds/bridge/object_schedule.hpp"

#include <algorithm>
#include <cmath>

namespace handd::dds {

namespace {

bool isHeld(const v1::ObjectFrame& o) {
    return o.grasp() == v1::GRASP_STATE_GRASPING || o.grasp() == v1::GRASP_STATE_SECURE_GRASP;
}

handd_msgs_msg_dds__ObjectGrasp_ graspOf(const v1::ObjectFrame& o) {
    return {o.id(), static_cast<std::uint8_t>(o.grasp()), o.hand()};
}

handd_msgs_msg_dds__ObjectGrasp_ freed(std::int32_t id) {
    return {id, static_cast<std::uint8_t>(v1::GRASP_STATE_FREE_HAND), 0};
}

} // namespace

void ObjectSchedule::configure(double refresh_hz) {
    refresh_hz_ = refresh_hz;
    replaced(count_);
}

void ObjectSchedule::replaced(std::size_t count) {
    count_ = count;
    all_ = true;
    changed_.clear();
    marked_.assign(count, 0);
    cursor_ = 0;
    credit_ = 0.0;
}

void ObjectSchedule::changed(int index) {
    if (all_ || index < 0 || static_cast<std::size_t>(index) >= count_ || marked_[index] != 0)
        return;
    marked_[index] = 1;
    changed_.push_back(index);
}

const std::vector<int>& ObjectSchedule::take(std::int64_t tick_ns) {
    picked_.clear();
    const std::int64_t elapsed_ns = last_ns_ == 0 ? 0 : tick_ns - last_ns_;
    last_ns_ = tick_ns;
    if (all_ || refresh_hz_ <= 0.0) {
        for (std::size_t i = 0; i < count_; ++i)
            picked_.push_back(static_cast<int>(i));
        for (const int i : changed_)
            marked_[i] = 0;
        changed_.clear();
        all_ = false;
        cursor_ = 0;
        credit_ = 0.0;
        return picked_;
    }
    picked_.swap(changed_);
    changed_.clear();
    // The round robin's share of this sample: the scene once per refresh period, by the ticks'
    // own time, a gap (or a clock step) counting as at most one period.
    const double period_s = 1.0 / refresh_hz_;
    const double elapsed_s = std::clamp(static_cast<double>(elapsed_ns) * 1e-9, 0.0, period_s);
    credit_ += static_cast<double>(count_) * elapsed_s * refresh_hz_;
    // (The epsilon: 1000 objects x 0.01 s x 1 Hz is 10 objects, not 9.999...)
    const auto owed =
        static_cast<std::size_t>(std::min(std::floor(credit_ + 1e-6), double(count_)));
    credit_ -= static_cast<double>(owed);
    for (std::size_t n = 0; n < owed; ++n) {
        const std::size_t i = cursor_;
        cursor_ = cursor_ + 1 == count_ ? 0 : cursor_ + 1;
        if (marked_[i] == 0) {
            marked_[i] = 1;
            picked_.push_back(static_cast<int>(i));
        }
    }
    for (const int i : picked_)
        marked_[i] = 0;
    return picked_;
}

void GraspSet::replaced(const google::protobuf::RepeatedPtrField<v1::ObjectFrame>& objects) {
    std::map<std::int32_t, handd_msgs_msg_dds__ObjectGrasp_> held;
    for (const v1::ObjectFrame& o : objects)
        if (isHeld(o))
            held.emplace(o.id(), graspOf(o));
    for (const auto& [id, grasp] : held_)
        if (!held.contains(id))
            released_[id] = freed(id);
    held_.swap(held);
}

void GraspSet::changed(const v1::ObjectFrame& object) {
    if (isHeld(object)) {
        held_[object.id()] = graspOf(object);
        released_.erase(object.id());
    } else if (held_.erase(object.id()) > 0) {
        released_[object.id()] = freed(object.id());
    }
}

void GraspSet::clear() {
    held_.clear();
    released_.clear();
}

const std::vector<handd_msgs_msg_dds__ObjectGrasp_>& GraspSet::take() {
    out_.clear();
    for (const auto& [id, grasp] : held_)
        out_.push_back(grasp);
    for (const auto& [id, grasp] : released_)
        out_.push_back(grasp);
    released_.clear();
    return out_;
}

} // namespace handd::dds
