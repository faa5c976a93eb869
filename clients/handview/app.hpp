// handview's two ways to run: a window, or one offscreen snapshot.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "clients/handview/gl/renderer.hpp"
#include "clients/handview/scene/camera_fit.hpp"
#include "clients/handview/scene/frame_scene.hpp"

namespace handd::view {

struct AppOptions {
    std::string connect;  // endpoint ("" default) unless replay is set
    std::string replay;   // a handlog recording
    std::string snapshot; // PNG to write; empty: open a window
    std::uint64_t after_frames = 0;
    std::string dump_frame; // recording of the Welcome and the frame drawn
    double timeout_s = 30.0;
    Viewport size{960, 640};
    CameraSpec camera;
    SceneOptions scene;
    RenderOptions render;
    bool overlay = true;
    double display_hz = 0.0;       // 0: the monitor's (60 offscreen)
    bool paced = true;             // paced LATEST (client::Options::pace_latest)
    std::string tls_ca;            // client::Options::tls_ca_file
    std::string tls_cert, tls_key; // client::Options::tls_cert_file, tls_key_file
    std::string read_token;        // client::Options::read_token, from --read-token-file
};

int runWindow(const AppOptions& options);
int runSnapshot(const AppOptions& options);

} // namespace handd::view
