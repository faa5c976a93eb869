// The poses `handctl calibrate` asks for (flat hand, fist, thumb out) and what each one sets.
#include "daemon/runtime/calibration_poses.hpp"

#include <cmath>

namespace handd::runtime {
namespace {

using model::jointIndex;

constexpr double kThumbAlongsideIndex = 0.5; // thumb abduction of the flat hand and the fist
constexpr double kOwnedRad = 0.1;            // a pose sets the channels it moves this much
constexpr double kMinMovedFraction = 0.1;    // of the default calibration's raw span

model::JointAngles flatAngles() {
    model::JointAngles a{};
    a[jointIndex(model::kThumb, model::kAbduction)] = kThumbAlongsideIndex;
    return a;
}

model::JointAngles fistAngles() {
    model::JointAngles a = flatAngles();
    for (int f = model::kIndex; f <= model::kLittle; ++f) {
        a[jointIndex(f, model::kFlex0)] = 1.5;
        a[jointIndex(f, model::kFlex1)] = 1.7;
        a[jointIndex(f, model::kFlex2)] = 1.1;
    }
    a[jointIndex(model::kThumb, model::kFlex0)] = 0.3;
    a[jointIndex(model::kThumb, model::kFlex1)] = 0.5;
    a[jointIndex(model::kThumb, model::kFlex2)] = 0.3;
    return a;
}

model::JointAngles thumbOutAngles() {
    model::JointAngles a = flatAngles();
    a[jointIndex(model::kThumb, model::kAbduction)] = -0.3;
    return a;
}

std::string channelList(const std::string& so_far, model::GloveLayout layout, int channel) {
    return so_far + (so_far.empty() ? "" : ", ") + std::to_string(channel) + " (" +
           model::channelMap(layout, channel).name + ")";
}

} // namespace

const char* poseName(CalibrationPose pose) {
    switch (pose) {
    case CalibrationPose::Flat:
        return "flat hand";
    case CalibrationPose::Fist:
        return "fist";
    case CalibrationPose::ThumbOut:
        return "thumb out";
    }
    return "pose";
}

const model::JointAngles& poseAngles(CalibrationPose pose) {
    static const model::JointAngles flat = flatAngles();
    static const model::JointAngles fist = fistAngles();
    static const model::JointAngles thumb_out = thumbOutAngles();
    switch (pose) {
    case CalibrationPose::Fist:
        return fist;
    case CalibrationPose::ThumbOut:
        return thumb_out;
    case CalibrationPose::Flat:
        break;
    }
    return flat;
}

std::array<double, model::kMaxChannels> channelAngles(model::GloveLayout layout,
                                                      const model::JointAngles& joints) {
    const int n = model::channelCount(layout);
    std::array<double, model::kMaxChannels> channel{};
    // Two passes settle a channel whose joint is also fed by a later channel (the little
    // finger's abduction: ring-middle plus little-ring).
    for (int pass = 0; pass < 2; ++pass) {
        for (int i = 0; i < n; ++i) {
            const model::ChannelTarget& first = model::channelMap(layout, i).targets[0];
            if (first.joint < 0 || first.coefficient == 0.0) {
                channel[static_cast<std::size_t>(i)] = 0.0;
                continue;
            }
            double others = 0.0;
            for (int j = 0; j < n; ++j)
                for (const model::ChannelTarget& t : model::channelMap(layout, j).targets)
                    if (j != i && t.joint == first.joint)
                        others += t.coefficient * channel[static_cast<std::size_t>(j)];
            channel[static_cast<std::size_t>(i)] =
                (joints[static_cast<std::size_t>(first.joint)] - others) / first.coefficient;
        }
    }
    return channel;
}

PoseOutcome applyPose(model::Calibration& c, CalibrationPose pose, std::span<const double> raw) {
    const int n = model::channelCount(c.layout);
    if (static_cast<int>(raw.size()) != n)
        return {false, "calibrate: the reading has " + std::to_string(raw.size()) +
                           " channels, the layout " + std::string(model::layoutName(c.layout)) +
                           " " + std::to_string(n)};
    const auto flat = channelAngles(c.layout, poseAngles(CalibrationPose::Flat));
    if (pose == CalibrationPose::Flat) {
        for (std::size_t i = 0; i < static_cast<std::size_t>(n); ++i)
            c.offset[i] = flat[i] - c.gain[i] * raw[i];
        return {true, "calibration: offsets from a flat hand"};
    }
    const auto target = channelAngles(c.layout, poseAngles(pose));
    const model::Calibration defaults = model::Calibration::defaults(c.layout);
    model::Calibration next = c;
    std::string kept;
    int owned = 0, set = 0;
    for (int k = 0; k < n; ++k) {
        const auto i = static_cast<std::size_t>(k);
        const double span = target[i] - flat[i];
        if (std::abs(span) < kOwnedRad || c.gain[i] == 0.0 || defaults.gain[i] == 0.0)
            continue;
        ++owned;
        const double raw_flat = (flat[i] - c.offset[i]) / c.gain[i];
        const double moved = raw[i] - raw_flat;
        if (std::abs(moved) < kMinMovedFraction * std::abs(span / defaults.gain[i])) {
            kept = channelList(kept, c.layout, k);
            continue;
        }
        next.gain[i] = span / moved;
        next.offset[i] = flat[i] - next.gain[i] * raw_flat;
        ++set;
    }
    const std::string what = poseName(pose);
    if (owned == 0)
        return {false, "calibrate " + what + ": the layout " +
                           std::string(model::layoutName(c.layout)) +
                           " has no channel this pose sets"};
    if (set == 0)
        return {false, "calibrate " + what + ": no channel moved from the flat reading (" + kept +
                           "): hold the pose and try again"};
    c = next;
    std::string message =
        "calibration: gains of " + std::to_string(set) + " channels from a " + what;
    if (!kept.empty())
        message += "; barely moved from flat, gains kept: " + kept;
    return {true, message};
}

} // namespace handd::runtime
