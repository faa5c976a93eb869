// Frames from a daemon, read on their own thread: connects, reconnects after a loss or a
// daemon restart, pings for the clock offset; the render thread only takes the newest.
#pragma once

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <thread>

#include "clients/handview/stream/clock_offset.hpp"
#include "clients/handview/stream/frame_source.hpp"
#include "clients/handview/stream/frame_stats.hpp"
#include "clients/handview/stream/scene_tracker.hpp"

namespace handd::client {
class Client;
}

namespace handd::view {

struct LiveOptions {
    std::string endpoint; // "" the default TCP endpoint
    DisplayWants wants;
    std::chrono::milliseconds retry{500}; // between connection attempts
    bool paced = true;       // paced LATEST: a FrameRead per frame (client::Options::pace_latest)
    std::string tls_ca_file; // tls:// endpoints (client::Options::tls_ca_file)
    std::string tls_cert_file, tls_key_file; // client::Options's, for mutual TLS
    std::string read_token;                  // client::Options::read_token
};

class LiveStream : public FrameSource {
public:
    explicit LiveStream(LiveOptions options);
    ~LiveStream() override; // stops the thread (within ~0.1 s)

    std::shared_ptr<const Snapshot> latest() const override;
    SourceStatus status() const override;
    void setWants(const DisplayWants& wants) override;

private:
    void run();
    // One connection until it is lost (`lost` says why); false when asked to stop.
    bool session(client::Client& c, std::string& lost);
    void handle(v1::ServerMessage& m, std::int64_t received_ns);
    void setConnection(std::string text, bool connected);
    bool waitOrStop(std::chrono::milliseconds d);

    LiveOptions options_;
    std::atomic<bool> stop_{false};
    std::atomic<bool> resubscribe_{false};

    mutable std::mutex mutex_; // guards everything below
    std::condition_variable wake_;
    std::shared_ptr<const Snapshot> latest_;
    SceneTracker scene_; // the Welcome, with the scene of each frame
    SourceStatus status_;
    FrameStats stats_;
    ClockOffset clock_;
    std::uint64_t received_ = 0;
    std::optional<std::uint64_t> first_seq_;

    std::thread thread_; // last: starts after everything it uses exists
};

} // namespace handd::view
