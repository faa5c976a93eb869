// Draws a FrameScene and the overlay panels into the current OpenGL 3.3 core context.
#pragma once

#include <array>
#include <memory>
#include <vector>

#include "clients/handview/scene/camera.hpp"
#include "clients/handview/scene/frame_scene.hpp"
#include "clients/handview/scene/overlay.hpp"

namespace handd::view {

struct RenderOptions {
    // Sensors (and normals) drawn over the hand and the objects, so a sensor behind the
    // object still shows its state; off: ordinary depth.
    bool sensors_on_top = true;
    float ghost_alpha = 0.35f;
};

class Renderer {
public:
    // Needs a current context; throws std::runtime_error if a shader does not build.
    Renderer();
    ~Renderer();
    Renderer(const Renderer&) = delete;
    Renderer& operator=(const Renderer&) = delete;

    // Into the bound framebuffer; `scene` may be null (nothing received yet). The overlay's
    // pixels are `viewport`'s; the framebuffer has `framebuffer_scale` times as many.
    void draw(const FrameScene* scene, const OrbitCamera& camera, Viewport viewport,
              const std::vector<Panel>& overlay, const RenderOptions& options,
              int framebuffer_scale = 1);

private:
    struct Gl;
    std::unique_ptr<Gl> gl_;
};

} // namespace handd::view
