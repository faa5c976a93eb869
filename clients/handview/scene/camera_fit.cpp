// Default framing and the --camera flag.
#include "clients/handview/scene/camera_fit.hpp"

#include <charconv>
#include <cmath>
#include <stdexcept>
#include <string>

namespace handd::view {

CameraSpec parseCameraSpec(std::string_view text) {
    double v[3] = {0, 0, 0};
    std::size_t start = 0;
    for (int i = 0; i < 3; ++i) {
        const std::size_t comma = i < 2 ? text.find(',', start) : text.size();
        if (comma == std::string_view::npos)
            throw std::invalid_argument("expected az,el,dist (degrees, degrees, metres)");
        const auto item = text.substr(start, comma - start);
        const auto [end, ec] = std::from_chars(item.data(), item.data() + item.size(), v[i]);
        if (ec != std::errc() || end != item.data() + item.size() || !std::isfinite(v[i]))
            throw std::invalid_argument("'" + std::string(item) +
                                        "' is not a number in az,el,dist");
        start = comma + 1;
    }
    if (!(v[2] > 0.0))
        throw std::invalid_argument("the distance in az,el,dist must be positive");
    // An elevation is an angle above the xy plane: past ±90 it would be the other azimuth's
    // (the camera draws at most ±89, where its +z up is still defined).
    if (v[1] < -90.0 || v[1] > 90.0)
        throw std::invalid_argument("the elevation in az,el,dist must be in [-90, 90] degrees");
    return {v[0], v[1], v[2]};
}

OrbitCamera fitCamera(const FrameScene& scene, const CameraSpec& spec) {
    OrbitCamera c;
    c.target = scene.centre;
    if (spec.azimuth_deg)
        c.azimuth_deg = *spec.azimuth_deg;
    if (spec.elevation_deg)
        c.elevation_deg = *spec.elevation_deg;
    // The sphere around the hand's box is much larger than the hand: three quarters of it
    // fill the height.
    const double fit = 0.75 * scene.radius / std::tan(glm::radians(c.fov_y_deg) / 2.0);
    c.distance = spec.distance ? *spec.distance : std::max(fit, 0.12);
    return c;
}

} // namespace handd::view
