// The daemon reader thread: connect, read, ping, reconnect; never touches GL.
#include "clients/handview/stream/live_stream.hpp"

#include <algorithm>

#include "handd/client.hpp"

namespace handd::view {

namespace {

using namespace std::chrono_literals;

constexpr std::int64_t kPingEveryNs = 1'000'000'000;
constexpr std::int64_t kFirstPingsEveryNs = 100'000'000; // a quick offset after connecting
constexpr int kFirstPings = 5;

std::string goodbyeText(const v1::Goodbye& g) {
    std::string reason = v1::GoodbyeReason_Name(g.reason());
    if (reason.rfind("GOODBYE_REASON_", 0) == 0)
        reason = reason.substr(15);
    return "daemon said goodbye (" + reason + (g.message().empty() ? "" : ": " + g.message()) + ")";
}

} // namespace

LiveStream::LiveStream(LiveOptions options)
    : options_(std::move(options)) {
    status_.source = options_.endpoint.empty() ? "tcp://127.0.0.1:7464" : options_.endpoint;
    status_.connection = "connecting";
    thread_ = std::thread([this] { run(); });
}

LiveStream::~LiveStream() {
    stop_ = true;
    wake_.notify_all();
    thread_.join();
}

std::shared_ptr<const Snapshot> LiveStream::latest() const {
    std::lock_guard lock(mutex_);
    return latest_;
}

SourceStatus LiveStream::status() const {
    std::lock_guard lock(mutex_);
    SourceStatus s = status_;
    // Rates of a lost connection would describe the past: shown as unknown until frames flow.
    s.tick_hz = s.connected ? stats_.tickHz() : 0.0;
    s.frame_hz = s.connected ? stats_.frameHz() : 0.0;
    s.clock_offset_ns = clock_.offsetNs();
    s.clock_rtt_ns = clock_.rttNs();
    s.latency_receive_ms = stats_.latencyReceiveMs();
    s.frames_dropped = stats_.dropped();
    s.frames_conflated = stats_.conflated();
    s.devices = stats_.devices();
    return s;
}

void LiveStream::setWants(const DisplayWants& wants) {
    std::lock_guard lock(mutex_);
    const double known_rate = options_.wants.tick_rate_hz;
    options_.wants = wants;
    options_.wants.tick_rate_hz = known_rate;
    resubscribe_ = true;
}

void LiveStream::setConnection(std::string text, bool connected) {
    std::lock_guard lock(mutex_);
    status_.connection = std::move(text);
    status_.connected = connected;
}

bool LiveStream::waitOrStop(std::chrono::milliseconds d) {
    std::unique_lock lock(mutex_);
    wake_.wait_for(lock, d, [this] { return stop_.load(); });
    return !stop_;
}

void LiveStream::run() {
    int attempts = 0;
    std::string why_lost; // of the last session, kept through the attempts that follow
    while (!stop_) {
        std::string lost;
        bool had_session = false;
        {
            client::Client c;
            try {
                if (!session(c, lost))
                    return;
                had_session = true;
            } catch (const std::exception& e) {
                lost = e.what();
            }
        }
        if (stop_)
            return;
        if (resubscribe_.exchange(false))
            continue;
        if (had_session) {
            std::lock_guard lock(mutex_);
            ++status_.reconnects;
            why_lost = lost;
            attempts = 0;
        }
        ++attempts;
        std::string text = why_lost.empty() ? std::string("cannot connect") : why_lost;
        text += "; reconnecting (attempt " + std::to_string(attempts);
        if (!had_session)
            text += ": " + lost;
        setConnection(text + ")", false);
        if (!waitOrStop(options_.retry))
            return;
    }
}

bool LiveStream::session(client::Client& c, std::string& lost) {
    DisplayWants wants;
    {
        std::lock_guard lock(mutex_);
        wants = options_.wants;
    }
    client::Options o;
    o.client_name = "handview";
    o.pace_latest = options_.paced; // set once, before the thread: read without the lock
    o.tls_ca_file = options_.tls_ca_file;
    o.tls_cert_file = options_.tls_cert_file;
    o.tls_key_file = options_.tls_key_file;
    o.read_token = options_.read_token;
    o.timeout = 2000ms;
    o.complete_objects = true; // every object drawn, from the scene kept from the deltas
    o.subscription = displaySubscription(wants);
    c.connect(options_.endpoint, o);
    // A daemon older than protocol minor 2 ignores max_rate_hz: ask again with a decimation,
    // which needs the tick rate only its Welcome tells.
    const double rate = c.welcome().tick_rate_hz();
    if (c.welcome().protocol_minor() < 2) {
        wants.tick_rate_hz = rate > 0.0 ? rate : wants.tick_rate_hz;
        wants.daemon_minor = c.welcome().protocol_minor();
        o.subscription = displaySubscription(wants);
        c.connect(options_.endpoint, o);
    }
    {
        std::lock_guard lock(mutex_);
        options_.wants.tick_rate_hz = rate > 0.0 ? rate : options_.wants.tick_rate_hz;
        scene_.reset(std::make_shared<const v1::Welcome>(c.welcome()));
        status_.connection = "connected";
        status_.connected = true;
        status_.nominal_tick_hz = rate;
        // The ticks between two frames, for counting conflated ones from seq gaps: the
        // decimation, or the ticks in one max_rate_hz interval.
        const auto& applied = c.welcome().subscription();
        status_.decimation = std::max(std::max(1u, applied.decimation()),
                                      displayDecimation(applied.max_rate_hz(), rate));
        stats_.reset();
        clock_.clear();
        first_seq_.reset();
    }

    std::int64_t next_ping = monotonicNowNs();
    int pings = 0;
    v1::ServerMessage m;
    while (!stop_) {
        if (resubscribe_) {
            lost = "resubscribing";
            return true;
        }
        const std::int64_t now = monotonicNowNs();
        if (now >= next_ping) {
            v1::ClientMessage ping;
            ping.mutable_ping()->set_client_time_ns(now);
            c.send(ping);
            next_ping = now + (++pings < kFirstPings ? kFirstPingsEveryNs : kPingEveryNs);
        }
        if (!c.next(m, 100ms)) {
            if (!c.connected()) {
                lost = c.goodbye() ? goodbyeText(*c.goodbye()) : "daemon gone (connection closed)";
                return true;
            }
            continue;
        }
        handle(m, monotonicNowNs());
    }
    return false;
}

void LiveStream::handle(v1::ServerMessage& m, std::int64_t received_ns) {
    std::lock_guard lock(mutex_);
    if (m.has_frame()) {
        auto snap = std::make_shared<Snapshot>();
        snap->welcome = scene_.forFrame(m.frame().seq());
        snap->frame.Swap(m.mutable_frame());
        snap->received_ns = received_ns;
        if (!first_seq_)
            first_seq_ = snap->frame.seq();
        snap->first_seq = *first_seq_;
        snap->number = ++received_;
        stats_.onFrame(snap->frame, received_ns, status_.decimation, clock_.offsetNs());
        latest_ = std::move(snap);
    } else if (m.has_pong()) {
        clock_.add(m.pong().client_time_ns(), m.pong().server().monotonic_ns(), received_ns);
    } else if (m.has_event()) {
        if (m.event().has_scene_changed())
            scene_.changed(m.event().scene_changed()); // its objects replace the Welcome's
        stats_.onEvent(m.event());
    }
}

} // namespace handd::view
