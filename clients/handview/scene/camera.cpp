// Orbit camera maths, shared by the GL renderer and the tests' projections.
#include "clients/handview/scene/camera.hpp"

#include <algorithm>
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

namespace handd::view {

namespace {

constexpr glm::dvec3 kUp{0.0, 0.0, 1.0};

} // namespace

glm::dvec3 OrbitCamera::eye() const {
    const double az = glm::radians(azimuth_deg);
    const double el = glm::radians(std::clamp(elevation_deg, -89.0, 89.0));
    return target + distance * glm::dvec3(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az),
                                          std::sin(el));
}

glm::dmat4 OrbitCamera::view() const {
    return glm::lookAt(eye(), target, kUp);
}

glm::dmat4 OrbitCamera::projection(double aspect) const {
    return glm::perspective(glm::radians(fov_y_deg), aspect, nearPlane(), farPlane());
}

void OrbitCamera::orbit(double d_azimuth_deg, double d_elevation_deg) {
    azimuth_deg = std::fmod(azimuth_deg + d_azimuth_deg, 360.0);
    elevation_deg = std::clamp(elevation_deg + d_elevation_deg, -89.0, 89.0);
}

void OrbitCamera::zoom(double factor) {
    distance = std::clamp(distance * factor, 0.02, 20.0);
}

void OrbitCamera::pan(double right_fraction, double up_fraction) {
    const glm::dmat4 v = view();
    // Rows of the view matrix are the camera's axes in world coordinates.
    const glm::dvec3 right(v[0][0], v[1][0], v[2][0]);
    const glm::dvec3 up(v[0][1], v[1][1], v[2][1]);
    const double visible = 2.0 * distance * std::tan(glm::radians(fov_y_deg) / 2.0);
    target += visible * (right_fraction * right + up_fraction * up);
}

std::optional<glm::dvec3> projectToPixel(const OrbitCamera& camera, Viewport viewport,
                                         const glm::dvec3& world) {
    const glm::dvec4 clip =
        camera.projection(viewport.aspect()) * camera.view() * glm::dvec4(world, 1.0);
    if (clip.w <= 0.0)
        return std::nullopt;
    const glm::dvec3 ndc = glm::dvec3(clip) / clip.w;
    return glm::dvec3((ndc.x + 1.0) * 0.5 * viewport.width, (1.0 - ndc.y) * 0.5 * viewport.height,
                      (ndc.z + 1.0) * 0.5);
}

double pixelsPerMetre(const OrbitCamera& camera, Viewport viewport, const glm::dvec3& world) {
    const glm::dvec4 in_eye = camera.view() * glm::dvec4(world, 1.0);
    const double depth = std::max(-in_eye.z, 1e-9);
    return viewport.height / (2.0 * depth * std::tan(glm::radians(camera.fov_y_deg) / 2.0));
}

} // namespace handd::view
