// The loop of handd-dds: frames and events in, samples out, the daemon's restarts survived.
#include "clients/dds/bridge/bridge.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <exception>
#include <mutex>
#include <thread>

#include "clients/dds/bridge/daemon_view.hpp"
#include "clients/dds/bridge/messages.hpp"
#include "clients/dds/bridge/names.hpp"
#include "clients/dds/bridge/object_schedule.hpp"
#include "clients/dds/bridge/publisher.hpp"
#include "clients/dds/bridge/rate_gate.hpp"
#include "handd/client.hpp"
#include "handd/endpoint.hpp"
#include "handd/hands.hpp"
#include "handd/subscriptions.hpp"

namespace handd::dds {

namespace {

using Clock = std::chrono::steady_clock;

// A session whose daemon has sent nothing for this long (its frames come at up to twice the
// fastest topic's rate, at least 2 Hz) is reported as not connected: the daemon is hung or
// stopped (docs/dds.md, status).
constexpr auto kSilentAfter = std::chrono::seconds(2);
// The daemon's counters are asked for (a StatusRequest) at most this often, and for a large
// scene less often still: the reply carries the whole scene too (some 2.5 MB at 16,384
// objects, ~15 ms to parse on the loop thread), so every 0.5 ms per object (8 s at 16,384)
// keeps that under 0.2 % of a core and out of most seconds' joint states.
constexpr auto kStatusRequestEvery = std::chrono::seconds(1);
constexpr auto kStatusRequestPerObject = std::chrono::microseconds(500);
// A status reply that never came (a daemon that lost it) does not stop the asking for ever.
constexpr auto kStatusReplyTimeout = std::chrono::seconds(10);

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
        // The frames' object deltas as they come, the whole scene in the client's kept scene:
        // a frame costs what changed, not the scene (docs/dds.md, "Objects").
        options_.complete_objects = false;
        options_.subscription = frameSubscription(config, options_.max_rate_hz);
        objects_wanted_ = std::ranges::any_of(kObjectTopics,
                                              [&](TopicId id) { return config.topic(id).enabled; });
        if (!objects_wanted_) {
            // No topic carries objects: the daemon need not send them at all.
            for (const v1::Content c : {v1::CONTENT_MEASURED_HAND, v1::CONTENT_CORRECTED_HAND,
                                        v1::CONTENT_SENSORS, v1::CONTENT_OPENXR_JOINTS})
                options_.subscription.add_contents(c);
        }
        tf_objects_.configure(config.topic(TopicId::Tf).objects_refresh_hz);
        marker_objects_.configure(config.topic(TopicId::Markers).objects_refresh_hz);
    }

    static constexpr std::array<TopicId, 3> kObjectTopics = {TopicId::Tf, TopicId::Markers,
                                                             TopicId::Contacts};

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
        // The heartbeat on its own thread: on schedule whatever the loop is doing (waiting for
        // the daemon, a connect or handshake that hangs, a long write).
        std::thread beat([this] { heartbeat(); });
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
                {
                    std::lock_guard lock(mutex_);
                    if (had_session_)
                        ++counters_.reconnects;
                }
                had_session_ = true;
                said_away = false;
                backoff = std::chrono::milliseconds(100);
                onWelcome();
            }
            askStatus();
            v1::ServerMessage message;
            if (!client_.next(message, std::chrono::milliseconds(200))) {
                if (!client_.connected())
                    onLost();
                continue;
            }
            heard();
            try {
                dispatch(message);
            } catch (const std::exception& e) {
                // A frame this bridge cannot map (a daemon of another minor with a count the
                // client library accepts): logged, counted, the stream goes on.
                if (counters_.bad_frames++ % 1000 == 0)
                    std::fprintf(stderr, "handd-dds: message not published: %s\n", e.what());
            }
        }
        {
            std::lock_guard lock(mutex_);
            stopping_ = true;
        }
        wake_.notify_all();
        beat.join();
        client_.close();
        std::lock_guard lock(mutex_);
        return counters_;
    }

private:
    void sleepFor(std::chrono::milliseconds total) {
        const auto until = Clock::now() + total;
        while (!stop_ && Clock::now() < until)
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }

    // The heartbeat thread: status at its rate in every state, until the loop ends.
    void heartbeat() {
        std::unique_lock lock(mutex_);
        while (!stopping_) {
            // Woken at least every 200 ms: `stop_` is set by a signal, which notifies nobody.
            wake_.wait_until(lock,
                             std::min(next_status_, Clock::now() + std::chrono::milliseconds(200)));
            if (stopping_ || stop_)
                break;
            if (Clock::now() >= next_status_)
                publishStatusLocked();
        }
    }

    // A message from the daemon: the session is alive. A silent one reported as not connected
    // is reported connected again at once.
    void heard() {
        bool was_silent = false;
        {
            std::lock_guard lock(mutex_);
            last_heard_ = Clock::now();
            was_silent = said_silent_;
        }
        if (was_silent)
            publishStatus();
    }

    // The daemon's device counters change all the time and no event carries them: a
    // StatusRequest at most every kStatusRequestEvery, its reply read by dispatch(). Sent
    // without waiting (control() would stall the frames). A daemon that refuses (a TCP peer
    // without the control token) is not asked again this session: the counters then stay as
    // of the Welcome.
    void askStatus() {
        if (!publisher_.enabled(TopicId::Status) || status_refused_)
            return;
        const Clock::time_point now = Clock::now();
        if (now < next_status_request_ ||
            (status_request_id_ != 0 && now < status_asked_at_ + kStatusReplyTimeout))
            return;
        const double rate = config_.topic(TopicId::Status).rate_hz;
        const auto period = std::chrono::duration_cast<Clock::duration>(
            std::chrono::duration<double>(1.0 / std::max(rate, 1e-3)));
        const auto scene_cost =
            kStatusRequestPerObject * static_cast<std::int64_t>(daemon_.objects().size());
        next_status_request_ =
            now + std::max<Clock::duration>({kStatusRequestEvery, period, scene_cost});
        v1::ClientMessage message;
        v1::Control& control = *message.mutable_control();
        status_request_id_ = ++last_request_id_;
        control.set_request_id(status_request_id_);
        control.mutable_status();
        status_asked_at_ = now;
        try {
            client_.send(message);
        } catch (const std::exception&) {
            status_request_id_ = 0; // the connection is going: next() says so
        }
    }

    void onStatusReply(const v1::ControlReply& reply) {
        if (reply.request_id() != status_request_id_)
            return;
        status_request_id_ = 0;
        if (!reply.ok()) {
            std::fprintf(stderr,
                         "handd-dds: %s: status refused (%s): the devices' counters stay as of "
                         "the connection\n",
                         endpoint_.c_str(), reply.message().c_str());
            status_refused_ = true;
            return;
        }
        std::lock_guard lock(mutex_);
        daemon_.status(reply.status());
    }

    void onWelcome() {
        const v1::Welcome& welcome = client_.welcome();
        std::fprintf(stderr, "handd-dds: connected to %s (handd %s, %.0f Hz, %d hand(s))\n",
                     endpoint_.c_str(), welcome.daemon_version().c_str(), welcome.tick_rate_hz(),
                     client::handCount(welcome));
        {
            std::lock_guard lock(mutex_);
            daemon_.welcome(welcome, endpoint_);
            last_heard_ = Clock::now();
        }
        pruneNames();
        status_request_id_ = 0;
        status_refused_ = false;
        next_status_request_ = Clock::now() + kStatusRequestEvery;
        tf_objects_.replaced(0);
        marker_objects_.replaced(0);
        grasps_.clear();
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
        {
            std::lock_guard lock(mutex_);
            daemon_.disconnected();
        }
        publishStatus();
    }

    // Names of objects the scene no longer has go (finding #9's growth): those of frames
    // still of the scene before come back until the next change, so the cache holds at most
    // two scenes' names.
    void pruneNames() {
        names_.pruneObjects([this](std::int32_t id) { return daemon_.object(id) != nullptr; });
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
                {
                    std::lock_guard lock(mutex_);
                    daemon_.device(event.device());
                }
                publishStatus();
            } else if (event.has_scene_changed()) {
                {
                    std::lock_guard lock(mutex_);
                    daemon_.scene(event.scene_changed().scene(), event.scene_changed().first_seq());
                }
                pruneNames();
                markers_.sceneReplaced();
                publishScene();
            } else if (event.has_frames_dropped()) {
                // Said at once: a recorder's subscriber learns of the gap before the frames
                // after it.
                {
                    std::lock_guard lock(mutex_);
                    counters_.frames_dropped += event.frames_dropped().count();
                }
                publishStatus();
            }
        } else if (message.has_control_reply()) {
            onStatusReply(message.control_reply());
        }
    }

    // The frame's objects into each object topic's schedule: a COMPLETE frame (or one of a
    // daemon before object deltas, whose every frame lists every object) replaces the scene,
    // a CHANGED one marks what it lists.
    void trackObjects(const v1::Frame& frame) {
        if (!objects_wanted_)
            return;
        const client::KeptScene& scene = client_.scene();
        if (frame.objects_scope() != v1::OBJECTS_SCOPE_CHANGED) {
            const auto count = static_cast<std::size_t>(scene.objects().size());
            tf_objects_.replaced(count);
            marker_objects_.replaced(count);
            grasps_.replaced(scene.objects());
            return;
        }
        for (const v1::ObjectFrame& o : frame.objects()) {
            const int i = scene.indexOf(o.id());
            tf_objects_.changed(i);
            marker_objects_.changed(i);
            grasps_.changed(o);
        }
    }

    bool due(TopicId id, std::int64_t tick_ns) {
        return publisher_.enabled(id) && gates_[static_cast<std::size_t>(id)].due(tick_ns);
    }

    void onFrame(const v1::Frame& frame) {
        ++counters_.frames;
        {
            std::lock_guard lock(mutex_);
            daemon_.frame(frame);
        }
        trackObjects(frame);
        const std::int64_t t = frame.tick_monotonic_ns();
        const v1::Welcome& welcome = daemon_.welcomeMessage();
        if (due(TopicId::JointStates, t) && joints_.fill(frame, welcome, names_, false))
            publisher_.write(TopicId::JointStates, &joints_.sample());
        if (due(TopicId::JointStatesMeasured, t) && joints_.fill(frame, welcome, names_, true))
            publisher_.write(TopicId::JointStatesMeasured, &joints_.sample());
        const auto* scene = &client_.scene().objects();
        if (due(TopicId::Tf, t) && tf_.fill(frame, welcome, names_, {scene, &tf_objects_.take(t)}))
            publisher_.write(TopicId::Tf, &tf_.sample());
        if (due(TopicId::Markers, t) &&
            markers_.fill(frame, daemon_, names_, {scene, &marker_objects_.take(t)}))
            publisher_.write(TopicId::Markers, &markers_.sample());
        if (due(TopicId::Contacts, t) && contacts_.fill(frame, daemon_, names_, grasps_.take()))
            publisher_.write(TopicId::Contacts, &contacts_.sample());
    }

    void publishStatus() {
        {
            std::lock_guard lock(mutex_);
            publishStatusLocked();
        }
        wake_.notify_all(); // the heartbeat's next is a period from now
    }

    // Under mutex_: the sample points into daemon_'s strings until written.
    void publishStatusLocked() {
        // The config refuses a status rate of 0; the heartbeat's period from the rate, at least
        // a millisecond.
        const double rate = std::max(config_.topic(TopicId::Status).rate_hz, 1e-6);
        const Clock::time_point now = Clock::now();
        next_status_ =
            now + std::max<Clock::duration>(std::chrono::milliseconds(1),
                                            std::chrono::duration_cast<Clock::duration>(
                                                std::chrono::duration<double>(1.0 / rate)));
        said_silent_ = daemon_.connected() && now - last_heard_ > kSilentAfter;
        if (!publisher_.enabled(TopicId::Status))
            return;
        status_.fill(daemon_, names_, wallNowNs(), counters_.reconnects, counters_.frames_dropped,
                     said_silent_);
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
    bool had_session_ = false;
    bool objects_wanted_ = false;
    ObjectSchedule tf_objects_, marker_objects_;
    GraspSet grasps_;
    // StatusRequests: the one awaiting its reply (0: none), when the next is due.
    std::uint64_t last_request_id_ = 0, status_request_id_ = 0;
    Clock::time_point status_asked_at_{}, next_status_request_{};
    bool status_refused_ = false;

    // The loop thread writes daemon_, counters_' reconnects and frames_dropped and these under
    // mutex_, and reads them without (it is the only writer); the heartbeat thread reads them
    // under it.
    std::mutex mutex_;
    std::condition_variable wake_;
    Clock::time_point next_status_{};
    Clock::time_point last_heard_{};
    bool said_silent_ = false;
    bool stopping_ = false;
};

} // namespace

BridgeCounters runBridge(const BridgeConfig& config, const std::atomic<bool>& stop) {
    Bridge bridge(config, stop);
    return bridge.run();
}

} // namespace handd::dds
