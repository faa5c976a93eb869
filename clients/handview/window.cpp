// handview's window: GLFW input drives the orbit camera and the toggles; each refresh draws
// the newest frame the stream thread has.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <ctime>
#include <iostream>
#include <memory>

#include <GLFW/glfw3.h>

#include "clients/handview/app.hpp"
#include "clients/handview/gl/gl_api.hpp"
#include "clients/handview/image/png_io.hpp"
#include "clients/handview/scene/overlay.hpp"
#include "clients/handview/stream/live_stream.hpp"
#include "clients/handview/stream/replay_stream.hpp"

namespace handd::view {

namespace {

constexpr double kOrbitDegPerPixel = 0.3;
constexpr double kOrbitKeyDeg = 5.0;
constexpr double kZoomStep = 0.9;
constexpr double kFollow = 0.1; // of the way to the hand per refresh

std::atomic<bool> g_stop{false};

void onSignal(int) {
    g_stop = true;
}

// The back buffer just drawn, as handview-YYYYmmdd-HHMMSS.png in the working directory.
void saveScreenshot(Viewport vp) {
    const std::size_t row = static_cast<std::size_t>(vp.width) * 4;
    std::vector<std::uint8_t> bottom_up(row * static_cast<std::size_t>(vp.height));
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadBuffer(GL_BACK);
    glReadPixels(0, 0, vp.width, vp.height, GL_RGBA, GL_UNSIGNED_BYTE, bottom_up.data());
    Image image{vp.width, vp.height, std::vector<std::uint8_t>(bottom_up.size())};
    for (int y = 0; y < vp.height; ++y)
        std::copy_n(bottom_up.data() + row * static_cast<std::size_t>(vp.height - 1 - y), row,
                    image.rgba.data() + row * static_cast<std::size_t>(y));
    char name[64];
    const std::time_t now = std::time(nullptr);
    std::strftime(name, sizeof(name), "handview-%Y%m%d-%H%M%S.png", std::localtime(&now));
    try {
        writePng(name, image);
        std::cout << "handview: saved " << name << '\n';
    } catch (const std::exception& e) {
        std::cerr << "handview: " << e.what() << '\n';
    }
}

struct Window {
    AppOptions options;
    std::unique_ptr<FrameSource> source;
    OrbitCamera camera;
    bool camera_fitted = false, follow = true, help = false, screenshot = false;
    bool dragging_orbit = false, dragging_pan = false;
    double last_x = 0, last_y = 0;
    DisplayWants wants;

    void resubscribe() {
        wants.style = options.scene.style;
        wants.ghost = options.scene.ghost;
        source->setWants(wants);
    }

    void key(GLFWwindow* w, int key) {
        switch (key) {
        case GLFW_KEY_ESCAPE:
        case GLFW_KEY_Q:
            glfwSetWindowShouldClose(w, GLFW_TRUE);
            break;
        case GLFW_KEY_H:
            help = !help;
            break;
        case GLFW_KEY_S:
            screenshot = true;
            break;
        case GLFW_KEY_G:
            options.scene.ghost = !options.scene.ghost;
            resubscribe();
            break;
        case GLFW_KEY_J:
            options.scene.style = options.scene.style == HandStyle::Bones ? HandStyle::OpenXrJoints
                                                                          : HandStyle::Bones;
            resubscribe();
            break;
        case GLFW_KEY_N:
            options.scene.normals = !options.scene.normals;
            break;
        case GLFW_KEY_X:
            options.render.sensors_on_top = !options.render.sensors_on_top;
            break;
        case GLFW_KEY_R:
            camera_fitted = false;
            follow = true;
            break;
        case GLFW_KEY_F:
            follow = !follow;
            break;
        case GLFW_KEY_P:
        case GLFW_KEY_SPACE:
            source->togglePause();
            break;
        case GLFW_KEY_LEFT:
            camera.orbit(-kOrbitKeyDeg, 0);
            break;
        case GLFW_KEY_RIGHT:
            camera.orbit(kOrbitKeyDeg, 0);
            break;
        case GLFW_KEY_UP:
            camera.orbit(0, kOrbitKeyDeg);
            break;
        case GLFW_KEY_DOWN:
            camera.orbit(0, -kOrbitKeyDeg);
            break;
        case GLFW_KEY_EQUAL:
        case GLFW_KEY_KP_ADD:
            camera.zoom(kZoomStep);
            break;
        case GLFW_KEY_MINUS:
        case GLFW_KEY_KP_SUBTRACT:
            camera.zoom(1.0 / kZoomStep);
            break;
        default:
            break;
        }
    }

    void cursor(GLFWwindow* w, double x, double y) {
        int width = 0, height = 0;
        glfwGetWindowSize(w, &width, &height);
        const double dx = x - last_x, dy = y - last_y;
        last_x = x;
        last_y = y;
        if (dragging_orbit)
            camera.orbit(-dx * kOrbitDegPerPixel, dy * kOrbitDegPerPixel);
        if (dragging_pan && height > 0) {
            camera.pan(-dx / height, dy / height);
            follow = false; // the user chose where to look
        }
    }
};

Window& of(GLFWwindow* w) {
    return *static_cast<Window*>(glfwGetWindowUserPointer(w));
}

void installCallbacks(GLFWwindow* w) {
    glfwSetKeyCallback(w, [](GLFWwindow* win, int key, int, int action, int) {
        if (action == GLFW_PRESS || action == GLFW_REPEAT)
            of(win).key(win, key);
    });
    glfwSetMouseButtonCallback(w, [](GLFWwindow* win, int button, int action, int) {
        auto& app = of(win);
        glfwGetCursorPos(win, &app.last_x, &app.last_y);
        const bool down = action == GLFW_PRESS;
        if (button == GLFW_MOUSE_BUTTON_LEFT)
            app.dragging_orbit = down;
        else
            app.dragging_pan = down;
    });
    glfwSetCursorPosCallback(
        w, [](GLFWwindow* win, double x, double y) { of(win).cursor(win, x, y); });
    glfwSetScrollCallback(w, [](GLFWwindow* win, double, double dy) {
        of(win).camera.zoom(std::pow(kZoomStep, dy));
    });
}

struct Glfw {
    Glfw() {
        glfwSetErrorCallback(
            [](int, const char* text) { std::cerr << "handview: " << text << '\n'; });
        if (!glfwInit())
            throw std::runtime_error("no display for a window (use --snapshot OUT.png headless)");
    }
    ~Glfw() { glfwTerminate(); }
};

} // namespace

int runWindow(const AppOptions& o) {
    Glfw glfw;
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
    glfwWindowHint(GLFW_SAMPLES, 4);
    const std::string title =
        "handview - " +
        (o.replay.empty() ? (o.connect.empty() ? "tcp://127.0.0.1:7464" : o.connect) : o.replay);
    GLFWwindow* w = glfwCreateWindow(o.size.width, o.size.height, title.c_str(), nullptr, nullptr);
    if (w == nullptr)
        throw std::runtime_error("cannot open an OpenGL 3.3 core window");
    glfwMakeContextCurrent(w);
    glfwSwapInterval(1);

    Window app;
    app.options = o;
    const GLFWvidmode* mode = glfwGetVideoMode(glfwGetPrimaryMonitor());
    app.wants.display_hz =
        o.display_hz > 0.0 ? o.display_hz
                           : (mode != nullptr && mode->refreshRate > 0 ? mode->refreshRate : 60.0);
    app.wants.style = o.scene.style;
    app.wants.ghost = o.scene.ghost;
    if (o.replay.empty())
        app.source = std::make_unique<LiveStream>(LiveOptions{.endpoint = o.connect,
                                                              .wants = app.wants,
                                                              .paced = o.paced,
                                                              .tls_ca_file = o.tls_ca,
                                                              .tls_cert_file = o.tls_cert,
                                                              .tls_key_file = o.tls_key,
                                                              .read_token = o.read_token});
    else
        app.source = std::make_unique<ReplayStream>(o.replay);
    glfwSetWindowUserPointer(w, &app);
    installCallbacks(w);

    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);
    Renderer renderer;
    std::shared_ptr<const Snapshot> drawn;
    FrameScene scene;
    SceneOptions built_with;
    while (!glfwWindowShouldClose(w) && !g_stop) {
        glfwPollEvents();
        auto latest = app.source->latest();
        const bool options_changed = built_with.style != app.options.scene.style ||
                                     built_with.ghost != app.options.scene.ghost ||
                                     built_with.normals != app.options.scene.normals;
        if (latest && (latest != drawn || options_changed)) {
            scene = buildScene(*latest->welcome, latest->frame, app.options.scene);
            built_with = app.options.scene;
            drawn = latest;
            if (!app.camera_fitted) {
                const OrbitCamera fitted = fitCamera(scene, app.options.camera);
                app.camera.target = fitted.target;
                app.camera.distance = fitted.distance;
                app.camera.azimuth_deg = fitted.azimuth_deg;
                app.camera.elevation_deg = fitted.elevation_deg;
                app.camera_fitted = true;
            }
        }
        // Every refresh, so the camera arrives even when the frames stop.
        if (drawn && app.follow)
            app.camera.target += kFollow * (scene.centre - app.camera.target);
        int width = 0, height = 0;
        glfwGetFramebufferSize(w, &width, &height);
        const Viewport viewport{std::max(width, 1), std::max(height, 1)};
        std::vector<Panel> panels;
        if (app.options.overlay)
            panels = layoutOverlay(statusInfo(app.source->status(), drawn.get(), monotonicNowNs()),
                                   app.help ? HelpPanel::Full : HelpPanel::Hint, viewport);
        renderer.draw(drawn ? &scene : nullptr, app.camera, viewport, panels, app.options.render);
        if (app.screenshot) {
            app.screenshot = false;
            saveScreenshot(viewport);
        }
        glfwSwapBuffers(w);
    }
    glfwDestroyWindow(w);
    return 0;
}

} // namespace handd::view
