// EGL without a window: a display from the surfaceless (or device) platform, a context with
// no surface, and framebuffer objects to draw into.
#include "clients/handview/gl/offscreen.hpp"

#include <algorithm>
#include <cstdio>
#include <stdexcept>

#include <EGL/egl.h>
#include <EGL/eglext.h>

#include "clients/handview/gl/gl_api.hpp"

namespace handd::view {

namespace {

std::string eglError() {
    char buf[16];
    std::snprintf(buf, sizeof(buf), "0x%04x", eglGetError());
    return buf;
}

struct Attempt {
    const char* name;
    EGLenum platform; // 0: eglGetDisplay(EGL_DEFAULT_DISPLAY)
};

// Initialises the first display that gives a GL 3.3 core context; `why` collects failures.
bool openContext(EGLDisplay& display, EGLContext& context, std::string& platform,
                 std::string& why) {
    const Attempt attempts[] = {{"surfaceless", EGL_PLATFORM_SURFACELESS_MESA},
                                {"device", EGL_PLATFORM_DEVICE_EXT},
                                {"default", 0}};
    for (const auto& a : attempts) {
        EGLDisplay d = EGL_NO_DISPLAY;
        if (a.platform == EGL_PLATFORM_DEVICE_EXT) {
            auto query = reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(
                eglGetProcAddress("eglQueryDevicesEXT"));
            EGLDeviceEXT device{};
            EGLint n = 0;
            if (query != nullptr && query(1, &device, &n) && n > 0)
                d = eglGetPlatformDisplay(a.platform, device, nullptr);
        } else if (a.platform != 0) {
            d = eglGetPlatformDisplay(a.platform, EGL_DEFAULT_DISPLAY, nullptr);
        } else {
            d = eglGetDisplay(EGL_DEFAULT_DISPLAY);
        }
        if (d == EGL_NO_DISPLAY) {
            why += std::string(" ") + a.name + ": no display (" + eglError() + ");";
            continue;
        }
        EGLint major = 0, minor = 0;
        if (!eglInitialize(d, &major, &minor)) {
            why += std::string(" ") + a.name + ": eglInitialize " + eglError() + ";";
            continue;
        }
        const EGLint config_attributes[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
        EGLConfig config = nullptr;
        EGLint configs = 0;
        eglChooseConfig(d, config_attributes, &config, 1, &configs);
        const EGLint context_attributes[] = {EGL_CONTEXT_MAJOR_VERSION,
                                             3,
                                             EGL_CONTEXT_MINOR_VERSION,
                                             3,
                                             EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                             EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                             EGL_NONE};
        EGLContext c = EGL_NO_CONTEXT;
        if (eglBindAPI(EGL_OPENGL_API))
            c = eglCreateContext(d, configs > 0 ? config : EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT,
                                 context_attributes);
        if (c == EGL_NO_CONTEXT || !eglMakeCurrent(d, EGL_NO_SURFACE, EGL_NO_SURFACE, c)) {
            why += std::string(" ") + a.name + ": no GL 3.3 core context (" + eglError() + ");";
            if (c != EGL_NO_CONTEXT)
                eglDestroyContext(d, c);
            eglTerminate(d);
            continue;
        }
        display = d;
        context = c;
        platform = a.name;
        return true;
    }
    return false;
}

} // namespace

OffscreenContext::OffscreenContext(int width, int height, int supersample)
    : width_(width)
    , height_(height)
    , scale_(std::clamp(supersample, 1, 4)) {
    EGLDisplay display = EGL_NO_DISPLAY;
    EGLContext context = EGL_NO_CONTEXT;
    std::string why;
    if (!openContext(display, context, platform_, why))
        throw std::runtime_error("no offscreen OpenGL 3.3 context through EGL:" + why);
    display_ = display;
    context_ = context;

    const int w = width * scale_, h = height * scale_;
    glGenFramebuffers(1, &fbo_);
    glGenRenderbuffers(1, &colour_);
    glGenRenderbuffers(1, &depth_);
    glBindRenderbuffer(GL_RENDERBUFFER, colour_);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, w, h);
    glBindRenderbuffer(GL_RENDERBUFFER, depth_);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, w, h);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, colour_);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
        throw std::runtime_error("offscreen framebuffer incomplete");
    bind();
}

OffscreenContext::~OffscreenContext() {
    glDeleteFramebuffers(1, &fbo_);
    glDeleteRenderbuffers(1, &colour_);
    glDeleteRenderbuffers(1, &depth_);
    eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    eglDestroyContext(display_, context_);
    eglTerminate(display_);
}

void OffscreenContext::bind() {
    glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
}

std::vector<std::uint8_t> OffscreenContext::readRgba() {
    const int w = width_ * scale_, h = height_ * scale_;
    std::vector<std::uint8_t> big(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 4);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo_);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, big.data());
    // Box filter of scale x scale samples; GL's rows start at the bottom.
    std::vector<std::uint8_t> out(static_cast<std::size_t>(width_) *
                                  static_cast<std::size_t>(height_) * 4);
    const int n = scale_ * scale_;
    for (int y = 0; y < height_; ++y)
        for (int x = 0; x < width_; ++x)
            for (int c = 0; c < 4; ++c) {
                int sum = 0;
                for (int sy = 0; sy < scale_; ++sy)
                    for (int sx = 0; sx < scale_; ++sx) {
                        const int gy = (height_ - 1 - y) * scale_ + sy, gx = x * scale_ + sx;
                        sum += big[(static_cast<std::size_t>(gy) * static_cast<std::size_t>(w) +
                                    static_cast<std::size_t>(gx)) *
                                       4 +
                                   static_cast<std::size_t>(c)];
                    }
                out[(static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) +
                     static_cast<std::size_t>(x)) *
                        4 +
                    static_cast<std::size_t>(c)] = static_cast<std::uint8_t>((sum + n / 2) / n);
            }
    return out;
}

std::string OffscreenContext::renderer() const {
    const auto* r = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
    return r != nullptr ? r : "?";
}

} // namespace handd::view
