// Places scenario objects and finger motions from the hand's own kinematics.
#include "daemon/sim/placement.hpp"

namespace handd::sim {

using model::JointAngles;
using model::Vec3;

model::Quat frameFromAxes(const Vec3& x_hint, const Vec3& z) {
    const Vec3 y = glm::normalize(glm::cross(z, x_hint));
    const Vec3 x = glm::cross(y, z);
    return glm::normalize(glm::quat_cast(model::Mat3(x, y, z)));
}

Vec3 sensorInWrist(const model::HandGeometry& hand, const JointAngles& angles, int sensor) {
    return model::sensorCentre(hand, model::Pose{}, angles, sensor);
}

JointAngles fingerDirection(const model::HandGeometry& hand, const JointAngles& angles, int finger,
                            int sensor, const Vec3& velocity) {
    // Numerical Jacobian, one column per joint of the finger.
    constexpr double h = 1e-6;
    std::array<Vec3, model::kJointsPerFinger> column{};
    for (int j = 0; j < model::kJointsPerFinger; ++j) {
        const std::size_t k = static_cast<std::size_t>(model::jointIndex(finger, j));
        JointAngles plus = angles;
        JointAngles minus = angles;
        plus[k] += h;
        minus[k] -= h;
        column[static_cast<std::size_t>(j)] =
            (sensorInWrist(hand, plus, sensor) - sensorInWrist(hand, minus, sensor)) / (2.0 * h);
    }
    // dq = J^T (J J^T + lambda I)^-1 v.
    model::Mat3 jjt(0.0);
    for (const Vec3& c : column) {
        jjt += glm::outerProduct(c, c);
    }
    jjt += model::Mat3(1e-6);
    const Vec3 y = glm::inverse(jjt) * velocity;
    JointAngles dq{};
    for (int j = 0; j < model::kJointsPerFinger; ++j) {
        dq[static_cast<std::size_t>(model::jointIndex(finger, j))] =
            glm::dot(column[static_cast<std::size_t>(j)], y);
    }
    return dq;
}

void reach(const model::HandGeometry& hand, JointAngles& angles, int finger, int sensor,
           const Vec3& target) {
    for (int iteration = 0; iteration < 60; ++iteration) {
        const Vec3 error = target - sensorInWrist(hand, angles, sensor);
        if (glm::length(error) < 1e-6) {
            return;
        }
        const JointAngles dq = fingerDirection(hand, angles, finger, sensor, error);
        for (std::size_t j = 0; j < angles.size(); ++j) {
            angles[j] += 0.5 * dq[j];
        }
        angles = model::clampToLimits(hand, angles);
    }
}

} // namespace handd::sim
