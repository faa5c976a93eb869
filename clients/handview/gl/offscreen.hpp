// A headless OpenGL 3.3 core context (EGL, Mesa's surfaceless platform first) rendering into
// a framebuffer object, for handview --snapshot without any display. Edges are smoothed by
// supersampling (drawn at `supersample` times the size, averaged down on reading): Mesa's
// multisample resolve blit leaks memory in llvmpipe, which the sanitizer builds report.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace handd::view {

class OffscreenContext {
public:
    // Throws std::runtime_error naming each EGL platform tried and why it failed.
    OffscreenContext(int width, int height, int supersample = 2);
    ~OffscreenContext();
    OffscreenContext(const OffscreenContext&) = delete;
    OffscreenContext& operator=(const OffscreenContext&) = delete;

    // Binds the framebuffer a Renderer then draws into, at scale() times the size.
    void bind();
    int scale() const { return scale_; }
    // Averaged down to width x height; RGBA8, rows from the top.
    std::vector<std::uint8_t> readRgba();
    // "surfaceless" (Mesa), "device" or "default", and the GL renderer string.
    const std::string& platform() const { return platform_; }
    std::string renderer() const;

private:
    int width_, height_, scale_;
    void* display_ = nullptr;
    void* context_ = nullptr;
    unsigned fbo_ = 0, colour_ = 0, depth_ = 0;
    std::string platform_;
};

} // namespace handd::view
