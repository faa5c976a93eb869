// handview's orbit camera and the projection a test uses to find a point's pixel.
#pragma once

#include <optional>

#include <glm/glm.hpp>

namespace handd::view {

struct Viewport {
    int width = 960;
    int height = 640;
    double aspect() const { return static_cast<double>(width) / static_cast<double>(height); }
};

// Orbits `target` with world +z up: azimuth about z from +x, elevation above the xy plane.
struct OrbitCamera {
    glm::dvec3 target{0.0};
    double azimuth_deg = 30.0;   // the default looks at the palm, thumb to the left, from
    double elevation_deg = 45.0; // the radial side: the pinch of the paper's Fig. 13
    double distance = 0.35;      // m
    double fov_y_deg = 35.0;

    glm::dvec3 eye() const;
    glm::dmat4 view() const;                    // world -> eye
    glm::dmat4 projection(double aspect) const; // eye -> clip, OpenGL conventions
    double nearPlane() const { return distance * 0.02; }
    double farPlane() const { return distance * 20.0; }

    void orbit(double d_azimuth_deg, double d_elevation_deg); // elevation kept within ±89°
    void zoom(double factor);                                 // distance *= factor, bounded
    // Moves the target in the view plane by a fraction of the visible height.
    void pan(double right_fraction, double up_fraction);
};

// Where a world point lands: x right and y down in pixels from the top-left corner (pixel
// (i, j) covers [i, i+1) x [j, j+1)), z the window depth in [0, 1] as glDepthRange's
// default; nullopt behind the camera.
std::optional<glm::dvec3> projectToPixel(const OrbitCamera& camera, Viewport viewport,
                                         const glm::dvec3& world);

// Pixels per metre at a point's distance from the eye (for a sphere's projected radius).
double pixelsPerMetre(const OrbitCamera& camera, Viewport viewport, const glm::dvec3& world);

} // namespace handd::view
