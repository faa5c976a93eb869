// The loop of handd-dds: frames and events in, samples out, the daemon's restarts survived.
#include "clients/dds/bridge/bridge.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <exception>
#include <thread>

#include "clients/dds/bridge/daemon_view.hpp"
#include "clients/dds/bridge/messages.hpp"
#include "clients/dds/bridge/names.hpp"
#include "clients/dds/bridge/publisher.hpp"
#include "clients/dds/bridge/rate_gate.hpp"
#include "handd/client.hpp"
#include "handd/endpoint.hpp"
#include "handd/hands.hpp"
#include "handd/subscriptions.hpp"

namespace handd::dds {

namespace {

using Clock = std::chrono::steady_clock;

std::int64_t wallNowNs() {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(
               std::chrono::system_clock::now().time_since_epoch())
        .count();
}

class Bridge {
public:
    Bridge(const BridgeConfig& config, const std::atomic<bool>& stop)
        : config_(config)
        , stop_(stop)
        , publisher_(config)
        , names_(config.frame_prefix, config.world_frame)
        , endpoint_(config.connect.empty() ? client::defaultUnixEndpoint() : config.connect) {
        options_.client_name = "handd-dds";
        options_.complete_objects = true;
        options_.subscription = frameSubscription(config, options_.max_rate_hz);
    }

    // Every frame (EVERY_FRAME) when a topic wants every tick (a recorder's rate 0: then no
    // tick is lost either). Otherwise the newest frames at twice the fastest topic's rate
    // (LATEST): the daemon decimates by tick time, and this side's gates by the same times,
    // so each topic keeps its rate while handd-dds parses a fraction of the ticks (at the
    // defaults a fifth of a 1 kHz loop's).
    static v1::Subscription frameSubscription(const BridgeConfig& config, double& max_rate_hz) {
        double fastest = 0.0;
        for (const TopicId id : {TopicId::JointStates, TopicId::JointStatesMeasured, TopicId::Tf,
                                 TopicId::Markers, TopicId::Contacts}) {
            const TopicSetting& topic = config.topic(id);
            if (!topic.enabled)
                continue;
            if (topic.rate_hz == 0.0)
                return client::everyFrameSubscription();
            fastest = std::max(fastest, topic.rate_hz);
        }
        v1::Subscription latest;
        latest.set_delivery(v1::DELIVERY_LATEST);
        max_rate_hz = 2.0 * std::max(fastest, 1.0);
        latest.set_max_rate_hz(max_rate_hz);
        return latest;
    }

    BridgeCounters run() {
        std::chrono::milliseconds backoff{100};
        bool said_away = false;
        publishStatus(); // "not connected" until the daemon answers
        while (!stop_) {
            if (!client_.connected()) {
                try {
                    client_.connect(endpoint_, options_);
                } catch (const std::exception& e) {
                    if (!said_away)
                        std::fprintf(stderr, "handd-dds: %s: %s; retrying\n", endpoint_.c_str(),
                                     e.what());
                    said_away = true;
                    sleepFor(backoff);
                    backoff =
                        std::min(backoff * 2, std::chrono::milliseconds(config_.reconnect_max_ms));
                    continue;
                }
                if (had_session_)
                    ++counters_.reconnects;
                had_session_ = true;
                said_away = false;
                backoff = std::chrono::milliseconds(100);
                onWelcome();
            }
            v1::ServerMessage message;
            if (!client_.next(message, std::chrono::milliseconds(200))) {
                if (!client_.connected())
                    onLost();
                continue;
            }
            try {
                dispatch(message);
            } catch (const std::exception& e) {
                // A frame this bridge cannot map (a daemon of another minor with a count the
                // client library accepts): logged, counted, the stream goes on.
                if (counters_.bad_frames++ % 1000 == 0)
                    std::fprintf(stderr, "handd-dds: message not published: %s\n", e.what());
            }
            if (Clock::now() >= next_status_)
                publishStatus();
        }
        client_.close();
        return counters_;
    }

private:
    void sleepFor(std::chrono::milliseconds total) {
        const auto until = Clock::now() + total;
        while (!stop_ && Clock::now() < until)
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }

    void onWelcome() {
        const v1::Welcome& welcome = client_.welcome();
        std::fprintf(stderr, "handd-dds: connected to %s (handd %s, %.0f Hz, %d hand(s))\n",
                     endpoint_.c_str(), welcome.daemon_version().c_str(), welcome.tick_rate_hz(),
                     client::handCount(welcome));
        daemon_.welcome(welcome, endpoint_);
        for (const TopicSpec& spec : topicTable())
            gates_[static_cast<std::size_t>(spec.id)].configure(config_.topic(spec.id).rate_hz,
                                                                welcome.tick_rate_hz());
        markers_.sceneReplaced();
        publishScene();
        publishStatus();
    }

    void onLost() {
        std::fprintf(stderr, "handd-dds: %s: connection lost%s%s; reconnecting\n",
                     endpoint_.c_str(), client_.goodbye() ? ": " : "",
                     client_.goodbye() ? client_.goodbye()->message().c_str() : "");
        daemon_.disconnected();
        publishStatus();
    }

    void dispatch(const v1::ServerMessage& message) {
        if (message.has_frame()) {
            onFrame(message.frame());
        } else if (message.has_event()) {
            const v1::Event& event = message.event();
            if (event.has_grasp() && publisher_.enabled(TopicId::GraspEvents)) {
                const auto sample = graspEventSample(event, daemon_, names_);
                publisher_.write(TopicId::GraspEvents, &sample);
            } else if (event.has_device()) {
                daemon_.device(event.device());
                publishStatus();
            } else if (event.has_scene_changed()) {
                daemon_.scene(event.scene_changed().scene(), event.scene_changed().first_seq());
                markers_.sceneReplaced();
                publishScene();
            } else if (event.has_frames_dropped()) {
                // Said at once: a recorder's subscriber learns of the gap before the frames
                // after it.
                counters_.frames_dropped += event.frames_dropped().count();
                publishStatus();
            }
        }
    }

    bool due(TopicId id, std::int64_t tick_ns) {
        return publisher_.enabled(id) && gates_[static_cast<std::size_t>(id)].due(tick_ns);
    }

    void onFrame(const v1::Frame& frame) {
        ++counters_.frames;
        daemon_.frame(frame);
        const std::int64_t t = frame.tick_monotonic_ns();
        const v1::Welcome& welcome = daemon_.welcomeMessage();
        if (due(TopicId::JointStates, t) && joints_.fill(frame, welcome, names_, false))
            publisher_.write(TopicId::JointStates, &joints_.sample());
        if (due(TopicId::JointStatesMeasured, t) && joints_.fill(frame, welcome, names_, true))
            publisher_.write(TopicId::JointStatesMeasured, &joints_.sample());
        if (due(TopicId::Tf, t) && tf_.fill(frame, welcome, names_))
            publisher_.write(TopicId::Tf, &tf_.sample());
        if (due(TopicId::Markers, t) && markers_.fill(frame, daemon_, names_))
            publisher_.write(TopicId::Markers, &markers_.sample());
        if (due(TopicId::Contacts, t) && contacts_.fill(frame, daemon_, names_))
            publisher_.write(TopicId::Contacts, &contacts_.sample());
    }

    void publishStatus() {
        const double rate = config_.topic(TopicId::Status).rate_hz;
        next_status_ =
            Clock::now() +
            (rate > 0 ? std::chrono::milliseconds(static_cast<int>(std::max(1.0, 1000.0 / rate)))
                      : std::chrono::hours(24));
        if (!publisher_.enabled(TopicId::Status))
            return;
        status_.fill(daemon_, names_, wallNowNs(), counters_.reconnects, counters_.frames_dropped);
        publisher_.write(TopicId::Status, &status_.sample());
    }

    void publishScene() {
        if (!publisher_.enabled(TopicId::Scene))
            return;
        scene_.fill(daemon_, names_, wallNowNs());
        publisher_.write(TopicId::Scene, &scene_.sample());
    }

    const BridgeConfig& config_;
    const std::atomic<bool>& stop_;
    Publisher publisher_;
    Names names_;
    std::string endpoint_;
    client::Options options_;
    client::Client client_;
    DaemonView daemon_;
    std::array<RateGate, kTopicCount> gates_;
    JointStateBuilder joints_;
    TfBuilder tf_;
    MarkerBuilder markers_;
    ContactBuilder contacts_;
    StatusBuilder status_;
    SceneBuilder scene_;
    BridgeCounters counters_;
    Clock::time_point next_status_{};
    bool had_session_ = false;
};

} // namespace

BridgeCounters runBridge(const BridgeConfig& config, const std::atomic<bool>& stop) {
    Bridge bridge(config, stop);
    return bridge.run();
}

} // namespace handd::dds
