// Pixel checks of a handview snapshot against the frame it drew: each sensor's state colour
// at its projected position, the objects' silhouettes, the background everywhere else.
#pragma once

#include <set>
#include <string>
#include <vector>

#include "clients/handview/image/png_io.hpp"
#include "clients/handview/scene/camera.hpp"
#include "clients/handview/scene/frame_scene.hpp"
#include "clients/handview/scene/overlay.hpp"

namespace handd::testing {

enum class PixelClass {
    Background,
    Bone,
    Ghost,
    Free,
    Correction,
    Contact,
    Object,
    Normal,
    Panel,
    Unknown
};
const char* name(PixelClass c);

// The palette entry nearest to the pixel, allowing for the renderer's shading (60-100 % of
// the colour); Unknown when none is near.
PixelClass classify(const std::uint8_t* rgba);

struct SnapshotReport {
    int sensors_checked = 0;
    std::set<int> states_checked; // v1::SensorState values
    int object_points = 0;
    int background_points = 0;
    std::vector<std::string> failures;
};

// The overlay's panels as handview prints them ("panel x,y,w,h" lines of its stdout).
std::vector<view::Panel> panelsFromOutput(const std::string& out);

SnapshotReport checkSnapshot(const view::Image& image, const view::FrameScene& scene,
                             const view::OrbitCamera& camera,
                             const std::vector<view::Panel>& panels);

} // namespace handd::testing
