// handview --snapshot: one frame (live or recorded) rendered offscreen into a PNG.
#include <iostream>
#include <thread>

#include "clients/handview/app.hpp"
#include "clients/handview/gl/offscreen.hpp"
#include "clients/handview/image/png_io.hpp"
#include "clients/handview/scene/overlay.hpp"
#include "clients/handview/stream/live_stream.hpp"
#include "clients/handview/stream/replay_stream.hpp"
#include "recording/session/session_recording.hpp"

namespace handd::view {

namespace {

constexpr double kOffscreenDisplayHz = 60.0;

// The first live frame at least `after` ticks past the first received, with the stream's
// figures at that moment. Throws on the timeout, saying what the connection was doing.
std::pair<Snapshot, SourceStatus> liveFrame(const AppOptions& o) {
    LiveOptions live;
    live.endpoint = o.connect;
    live.paced = o.paced;
    live.tls_ca_file = o.tls_ca;
    live.tls_cert_file = o.tls_cert;
    live.tls_key_file = o.tls_key;
    live.read_token = o.read_token;
    live.wants.display_hz = o.display_hz > 0.0 ? o.display_hz : kOffscreenDisplayHz;
    live.wants.style = o.scene.style;
    live.wants.ghost = o.scene.ghost;
    LiveStream stream(live);
    const auto deadline =
        std::chrono::steady_clock::now() + std::chrono::duration<double>(o.timeout_s);
    for (;;) {
        const auto s = stream.latest();
        if (s && s->frame.seq() - s->first_seq >= o.after_frames)
            return {*s, stream.status()};
        if (std::chrono::steady_clock::now() > deadline)
            throw std::runtime_error("no frame " + std::to_string(o.after_frames) +
                                     " ticks in within " + std::to_string(o.timeout_s) + " s (" +
                                     stream.status().connection + ")");
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
}

std::pair<Snapshot, SourceStatus> recordedFrame(const AppOptions& o) {
    auto r = recordedFrameAfter(o.replay, o.after_frames);
    if (!r.reached)
        std::cerr << "handview: the recording ends "
                  << r.snapshot.frame.seq() - r.snapshot.first_seq
                  << " ticks after its first frame; drawing its last\n";
    SourceStatus s;
    s.source = "replay " + o.replay;
    s.connection = "recorded frame " + std::to_string(r.snapshot.number);
    s.connected = true;
    s.live = false;
    s.nominal_tick_hz = r.snapshot.welcome->tick_rate_hz();
    s.decimation = std::max(1u, r.snapshot.welcome->subscription().decimation());
    return {std::move(r.snapshot), s};
}

void dumpFrame(const std::string& path, const Snapshot& s) {
    recording::SessionRecordingWriter w(path, *s.welcome);
    v1::ServerMessage m;
    *m.mutable_frame() = s.frame;
    w.write(m);
    w.flush();
}

} // namespace

int runSnapshot(const AppOptions& o) {
    // The context first: without one there is nothing to wait for.
    OffscreenContext gl(o.size.width, o.size.height);
    Renderer renderer;
    auto [snap, status] = o.replay.empty() ? liveFrame(o) : recordedFrame(o);
    const FrameScene scene = buildScene(*snap.welcome, snap.frame, o.scene);
    const OrbitCamera camera = fitCamera(scene, o.camera);
    std::vector<Panel> panels;
    if (o.overlay)
        panels =
            layoutOverlay(statusInfo(status, &snap, monotonicNowNs()), HelpPanel::None, o.size);
    renderer.draw(&scene, camera, o.size, panels, o.render, gl.scale());
    writePng(o.snapshot, Image{o.size.width, o.size.height, gl.readRgba()});
    if (!o.dump_frame.empty())
        dumpFrame(o.dump_frame, snap);
    // What a test or a script needs to find things in the image.
    std::cout << "handview: wrote " << o.snapshot << " (" << o.size.width << "x" << o.size.height
              << ", EGL " << gl.platform() << ", " << gl.renderer() << ")\n"
              << "frame seq " << snap.frame.seq() << ", " << snap.frame.seq() - snap.first_seq
              << " ticks after the first\n"
              << "camera " << camera.azimuth_deg << "," << camera.elevation_deg << ","
              << camera.distance << " target " << camera.target.x << "," << camera.target.y << ","
              << camera.target.z << "\n";
    for (const auto& p : panels)
        std::cout << "panel " << p.x << "," << p.y << "," << p.width << "," << p.height << "\n";
    return 0;
}

} // namespace handd::view
