// handview: draw what a handd daemon streams (or a handlog recording), in a window or offscreen.
#include <iostream>

#include <CLI/CLI.hpp>

#include "clients/flags/command_line.hpp"
#include "clients/flags/connection_flags.hpp"
#include "clients/handview/app.hpp"
#include "handd/client.hpp"

namespace {

handd::view::Viewport parseSize(const std::string& text) {
    const auto x = text.find('x');
    int w = 0, h = 0;
    try {
        if (x == std::string::npos)
            throw std::invalid_argument("no x");
        w = std::stoi(text.substr(0, x));
        h = std::stoi(text.substr(x + 1));
    } catch (const std::exception&) {
        throw CLI::ValidationError("--size", "expected WxH, e.g. 960x640");
    }
    if (w < 16 || h < 16 || w > 8192 || h > 8192)
        throw CLI::ValidationError("--size", "width and height between 16 and 8192");
    return {w, h};
}

} // namespace

int main(int argc, char** argv) {
    using namespace handd::view;
    CLI::App app{"handview: draw the corrected hand, the sensors and the objects a handd "
                 "daemon streams"};
    handd::client_flags::addVersionFlag(app, "handview");
    AppOptions o;
    std::string size, camera;
    bool joints = false, ghost = false, no_normals = false, depth_sensors = false,
         no_overlay = false;
    std::string read_token_file;
    auto* connect = handd::client_flags::addConnectionFlags(
        app, {o.connect, o.tls_cert, o.tls_key, o.tls_ca, read_token_file}, "tcp://127.0.0.1:7464",
        "server.read_token_file");
    app.add_option("--replay", o.replay, "draw a handlog recording instead of a daemon")
        ->excludes(connect);
    auto* snapshot = app.add_option(
        "--snapshot", o.snapshot, "render offscreen (no display needed) into this PNG, then exit");
    app.add_option("--after-frames", o.after_frames,
                   "snapshot: draw the first frame at least N ticks after the first received")
        ->needs(snapshot);
    app.add_option("--dump-frame", o.dump_frame,
                   "snapshot: also write the Welcome and the frame drawn, as a recording")
        ->needs(snapshot);
    namespace flags = handd::client_flags;
    app.add_option("--timeout", o.timeout_s,
                   "snapshot: give up after S seconds, 0 < S <= 1e9 (default 30)")
        ->needs(snapshot)
        ->check(flags::positiveNumber(1e9));
    app.add_option("--size", size, "window or image size WxH (default 960x640)");
    app.add_option("--camera", camera,
                   "az,el,dist: azimuth and elevation in degrees (world +z up), distance in m "
                   "(default 30,45 and a distance that fits the hand); elevation in [-90, 90]");
    app.add_flag("--joints", joints, "draw the 26 OpenXR joints instead of the bones");
    app.add_flag("--ghost", ghost, "also draw the measured hand, translucent");
    app.add_flag("--no-normals", no_normals, "no contact normals");
    app.add_flag("--depth-sensors", depth_sensors,
                 "sensors hidden behind the hand or objects (default: drawn over them)");
    app.add_flag("--no-overlay", no_overlay, "no text");
    app.add_option("--display-rate", o.display_hz,
                   "frames per second to subscribe to, > 0 (default: the monitor's, 60 "
                   "offscreen)")
        ->check(flags::positiveNumber());
    app.add_flag("--paced,!--unpaced", o.paced,
                 "paced LATEST (default; protocol minor 4): the daemon keeps at most its window "
                 "of frames unread, so a slow link gets the newest frame, not a backlog; "
                 "--unpaced: written whenever the daemon's socket queue is empty");
    if (const auto exit = handd::client_flags::parseCommandLine(app, argc, argv, "handview"))
        return *exit;
    try {
        if (!read_token_file.empty())
            o.read_token = handd::client::readTokenFile(read_token_file);
    } catch (const std::runtime_error& e) {
        std::cerr << "handview: --read-token-file: " << e.what() << '\n';
        return 2;
    }
    try {
        if (!size.empty())
            o.size = parseSize(size);
        if (!camera.empty())
            o.camera = parseCameraSpec(camera);
    } catch (const CLI::ValidationError& e) {
        return handd::client_flags::usageExit(app, e);
    } catch (const std::invalid_argument& e) {
        std::cerr << "handview: --camera: " << e.what() << '\n';
        return 2;
    }
    o.scene.style = joints ? HandStyle::OpenXrJoints : HandStyle::Bones;
    o.scene.ghost = ghost;
    o.scene.normals = !no_normals;
    o.render.sensors_on_top = !depth_sensors;
    o.overlay = !no_overlay;
    try {
        return o.snapshot.empty() ? runWindow(o) : runSnapshot(o);
    } catch (const std::exception& e) {
        std::cerr << "handview: " << e.what() << '\n';
        return 1;
    }
}
