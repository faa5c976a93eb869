// The camera a view starts with: looking at the scene's centre from a given or default
// direction, far enough to see the hand and the objects near it.
#pragma once

#include <optional>
#include <string_view>

#include "clients/handview/scene/camera.hpp"
#include "clients/handview/scene/frame_scene.hpp"

namespace handd::view {

struct CameraSpec {
    std::optional<double> azimuth_deg, elevation_deg, distance;
};

// "az,el,dist" (degrees, degrees, metres); throws std::invalid_argument.
CameraSpec parseCameraSpec(std::string_view text);

OrbitCamera fitCamera(const FrameScene& scene, const CameraSpec& spec);

} // namespace handd::view
