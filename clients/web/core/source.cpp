// The frame/event thread and the status thread, each with its own client::Client.
#include "clients/web/core/source.hpp"

#include <chrono>
#include <cstdio>
#include <ctime>

#include "clients/web/core/scene_update.hpp"
#include "handd/client.hpp"

namespace handd::web {

namespace {

std::uint64_t wallNs() {
    timespec ts{};
    clock_gettime(CLOCK_REALTIME, &ts);
    return static_cast<std::uint64_t>(ts.tv_sec) * 1000000000u +
           static_cast<std::uint64_t>(ts.tv_nsec);
}

PayloadPtr payloadOf(const google::protobuf::MessageLite& message, std::uint64_t timestamp_ns) {
    auto p = std::make_shared<Payload>();
    message.SerializeToString(&p->bytes);
    p->timestamp_ns = timestamp_ns;
    return p;
}

} // namespace

Source::Source(std::string endpoint, std::string status_token, SourceSink& sink,
               SourceAccess access)
    : endpoint_(std::move(endpoint))
    , status_token_(std::move(status_token))
    , access_(std::move(access))
    , sink_(sink) {
    frames_ = std::thread([this] { frames(); });
    status_ = std::thread([this] { status(); });
}

Source::~Source() {
    stop_ = true;
    frames_.join();
    status_.join();
}

bool Source::sleepUnlessStopped(int ms) {
    for (int i = 0; i < ms / 50 && !stop_; ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
    return !stop_;
}

void Source::frames() {
    std::string last_error;
    while (!stop_) {
        try {
            client::Client c;
            client::Options options;
            options.client_name = "handd-web";
            options.read_token = access_.read_token;
            options.tls_ca_file = access_.tls_ca_file;
            options.subscription.set_delivery(v1::DELIVERY_LATEST);
            options.max_rate_hz = 0.0; // every tick; conflated to the newest by the library
            // Frames as deltas: every object is filled in below, only into the frames a viewer
            // is sent (the library's complete frames copied the whole scene at every tick).
            options.complete_objects = false;
            c.connect(endpoint_, options);
            v1::Welcome welcome = c.welcome();
            sink_.onWelcome(payloadOf(welcome, wallNs()));
            sink_.onLink(true, "connected to " + endpoint_);
            last_error.clear();
            v1::ServerMessage message;
            foxglove::SceneUpdate scene;
            SceneShapes shapes(welcome.scene());
            // A whole scene's ObjectFrames, filled again for each frame a viewer takes.
            google::protobuf::RepeatedPtrField<v1::ObjectFrame> every;
            while (!stop_ && c.connected()) {
                if (!c.next(message, std::chrono::milliseconds(200)))
                    continue;
                if (message.has_frame()) {
                    const std::int64_t now =
                        std::chrono::steady_clock::now().time_since_epoch().count();
                    const bool frames = sink_.wants(Channel::Frame, now);
                    const bool scenes = sink_.wants(Channel::Scene, now);
                    if (!frames && !scenes)
                        continue; // read all the same: the library keeps the scene from it
                    v1::Frame& frame = *message.mutable_frame();
                    // As the library's complete_objects has it: once it has had a whole scene.
                    const bool filled = c.scene().seq() > 0;
                    if (filled) {
                        frame.mutable_objects()->Swap(&every);
                        c.scene().fill(frame);
                    }
                    const auto ts = static_cast<std::uint64_t>(frame.tick_wall_ns());
                    PayloadPtr scene_payload, frame_payload;
                    if (scenes) {
                        buildSceneUpdate(welcome, shapes, frame, scene);
                        scene_payload = payloadOf(scene, ts);
                    }
                    if (frames)
                        frame_payload = payloadOf(frame, ts);
                    if (filled)
                        frame.mutable_objects()->Swap(&every);
                    sink_.onFrame(std::move(frame_payload), std::move(scene_payload));
                } else if (message.has_event()) {
                    const v1::Event& event = message.event();
                    // A new scene: the shapes the scene channel and the page draw from.
                    if (event.has_scene_changed()) {
                        *welcome.mutable_scene() = event.scene_changed().scene();
                        shapes.assign(welcome.scene());
                        sink_.onWelcome(payloadOf(welcome, wallNs()));
                    }
                    sink_.onEvent(payloadOf(event, wallNs()));
                }
            }
            if (!stop_)
                sink_.onLink(false, "handd closed the connection");
        } catch (const std::exception& e) {
            if (e.what() != last_error) {
                last_error = e.what();
                sink_.onLink(false, last_error);
            }
        }
        sleepUnlessStopped(500);
    }
}

void Source::status() {
    std::string last_error;
    while (!stop_) {
        try {
            client::Client c;
            client::Options options;
            options.client_name = "handd-web status";
            options.read_token = access_.read_token;
            options.tls_ca_file = access_.tls_ca_file;
            options.subscription.set_no_frames(true);
            options.auth_token = status_token_;
            c.connect(endpoint_, options);
            while (!stop_ && c.connected()) {
                sink_.onStatus(payloadOf(c.status(), wallNs()));
                // What came beside the reply (every scene_changed, device and grasp event:
                // the frames thread sends them on) waits in the client for next(): read and
                // dropped here, or each large scene loaded would be kept for good.
                v1::ServerMessage unread;
                while (c.next(unread, std::chrono::milliseconds(0))) {
                }
                if (!sleepUnlessStopped(1000))
                    break;
            }
        } catch (const std::exception& e) {
            // Said once: a refusal (no token over TCP) would otherwise repeat every second.
            if (e.what() != last_error) {
                last_error = e.what();
                std::fprintf(stderr,
                             "handd-web: no status from handd (%s); the page shows the "
                             "devices of the Welcome\n",
                             e.what());
            }
        }
        sleepUnlessStopped(1000);
    }
}

} // namespace handd::web
