// The test runtime's reference spaces in its stage, known to the tests too: LOCAL fixed, VIEW
// moving with time; rigid transforms in double and XrTime's epoch.
#pragma once

#include <cmath>
#include <cstdint>

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>
#include <openxr/openxr.h>

namespace handd::openxr::test {

// XrTime is CLOCK_MONOTONIC plus this, so that a time the layer forgot to convert is wrong.
inline constexpr std::int64_t kXrTimeFromMonotonicNs = 1'000'000'000'000;

struct Rigid {
    glm::dquat rotation{1.0, 0.0, 0.0, 0.0};
    glm::dvec3 translation{0.0};
    glm::dvec3 apply(const glm::dvec3& p) const { return rotation * p + translation; }
    // this * other: other's frame expressed in this one's parent.
    Rigid then(const Rigid& other) const {
        return {rotation * other.rotation, apply(other.translation)};
    }
    Rigid inverse() const {
        const glm::dquat r = glm::inverse(rotation);
        return {r, -(r * translation)};
    }
};

inline Rigid fromXr(const XrPosef& p) {
    return {glm::dquat(p.orientation.w, p.orientation.x, p.orientation.y, p.orientation.z),
            glm::dvec3(p.position.x, p.position.y, p.position.z)};
}

inline XrPosef toXr(const Rigid& r) {
    const glm::dquat q = glm::normalize(r.rotation);
    XrPosef p;
    p.orientation = {static_cast<float>(q.x), static_cast<float>(q.y), static_cast<float>(q.z),
                     static_cast<float>(q.w)};
    p.position = {static_cast<float>(r.translation.x), static_cast<float>(r.translation.y),
                  static_cast<float>(r.translation.z)};
    return p;
}

// stage_from_reference of each reference space at `time`.
inline Rigid stageFromReference(XrReferenceSpaceType type, XrTime time) {
    if (type == XR_REFERENCE_SPACE_TYPE_LOCAL)
        return {glm::angleAxis(0.5, glm::dvec3(0.0, 1.0, 0.0)), glm::dvec3(0.4, 0.0, -0.7)};
    if (type == XR_REFERENCE_SPACE_TYPE_VIEW) {
        const double t = std::fmod(static_cast<double>(time) * 1e-9, 1000.0);
        return {glm::angleAxis(0.3 * std::sin(t), glm::dvec3(0.0, 1.0, 0.0)) *
                    glm::angleAxis(0.2, glm::dvec3(1.0, 0.0, 0.0)),
                glm::dvec3(0.1 * std::sin(2.0 * t), 1.6, 0.05 * std::cos(t))};
    }
    return {};
}

} // namespace handd::openxr::test
