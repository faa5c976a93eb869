// A blocking handd client: connect, Hello -> Welcome, frames and events, ping, control.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "handd/scene.hpp"
#include "handd/v1/handd.pb.h"

namespace handd::client {

// The protocol this library speaks (docs/protocol.md, Versioning): its Hello says it.
inline constexpr std::uint32_t kProtocolMajor = 1;
inline constexpr std::uint32_t kProtocolMinor = 10;

// A display's refresh rate, for LATEST clients that do not say theirs (Options::max_rate_hz).
inline constexpr double kDefaultMaxRateHz = 60.0;

struct Options {
    std::string client_name = "handd-client";
    v1::Subscription subscription; // default: everything, LATEST, at most max_rate_hz
    // A LATEST subscription that leaves its max_rate_hz 0 is sent with this one, so a renderer
    // gets the newest frame at about its display's rate (60 Hz by default) instead of every
    // tick. 0: every tick. EVERY_FRAME and no_frames subscriptions are sent as they are.
    double max_rate_hz = kDefaultMaxRateHz;
    // LATEST: next() reads all the socket has and returns the newest frame in it (the events
    // and replies among them in order, none skipped). The server keeps at most one frame in
    // its own kernel queue, but over TCP what it sent already sits in this side's receive
    // buffer, old after a pause: without this, a client would read those one by one. Only
    // when next() is not asked for the raw bytes. false: every frame as it came.
    bool conflate_latest = true;
    // LATEST: ask for a paced subscription (protocol minor 4): next() says FrameRead for each
    // frame it returns, and the server keeps at most its window of frames written and unread
    // (one; more on a link whose round trip is long against the frame interval, so a far,
    // fast link keeps its rate: docs/protocol.md). Over a slow link the frames then never
    // queue in the network (2 Mbit/s, 60 Hz: 25 ms old at p50 instead of 77 ms,
    // docs/performance.md); on loopback it costs the server a read per frame and the client
    // nothing of its rate. On by default; false: the server writes whenever the kernel's
    // queue is empty. A server of minor 3 or older echoes no `paced`: frames come unpaced.
    bool pace_latest = true;
    // SO_RCVBUF of a LATEST subscription's TCP socket, set before connecting; 0: the kernel's.
    // Small ones (8 KiB) made loopback TCP drop and retransmit at 1 kHz: conflate instead.
    int latest_receive_buffer_bytes = 0;
    std::chrono::milliseconds timeout{5000}; // connect and handshake
    std::size_t max_message_bytes = 16 * 1024 * 1024;
    // The daemon's --auth-token-file token, put into every Control whose own is empty.
    // Control over TCP needs it; a Unix-socket peer of the daemon's own user needs none.
    std::string auth_token;
    // tls:// endpoints (docs/protocol.md, TLS and the read token): the PEM file of the CA
    // the daemon's certificate must chain to; empty: the system's trust store. The name in
    // the endpoint (a DNS name, also sent as SNI, or an IP address) must be the
    // certificate's; a wrong CA or name fails connect() saying so.
    std::string tls_ca_file;
    // A daemon with server.tls_client_ca asks for this client's certificate (PEM chain) and
    // its private key; both empty: none is offered.
    std::string tls_cert_file;
    std::string tls_key_file;
    // The daemon's server.read_token_file token, sent in the Hello: a daemon that has one
    // streams to TCP clients beyond loopback (or, with require_read_token, to every TCP
    // client) only with it, and says Goodbye(UNAUTHORISED) otherwise. Empty: auth_token is
    // sent in its place (the daemon accepts its control token there too).
    std::string read_token;
    // Minor 8 (object deltas, docs/protocol.md): a daemon sends a frame's objects whole
    // (objects_scope COMPLETE) only now and then, and otherwise only those that changed
    // (CHANGED). The Client keeps the whole scene from them (scene()). true: next() hands out
    // every frame with every object in `objects`, scene order, from that table, as frames of
    // a daemon before minor 8 had them: code that reads frame.objects() sees the whole scene.
    // It costs a copy of the scene per CHANGED frame returned. false (loggers of large
    // scenes): a CHANGED frame lists the objects that changed since the frame next() returned
    // before, which its objects_base_seq names; the changes of frames next() did not return
    // (conflated, or read while control() waited) are folded in, and a COMPLETE frame among
    // those makes the frame COMPLETE. The whole scene is in scene(). Either way `raw` bytes
    // are as received.
    bool complete_objects = true;
    // How long status(), setParameter(), loadScene(), resetContacts() and calibrate() wait
    // for their reply.
    std::chrono::milliseconds reply_timeout{5000};
};

// The subscription a Hello carries for `options`: its subscription, with the default
// max_rate_hz and pace_latest applied to a LATEST one.
v1::Subscription helloSubscription(const Options& options);

// The first line of a token file (the daemon's server.read_token_file or auth_token_file),
// blanks (space, tab, CR) around it removed: every client reads token files by this rule.
// Throws std::runtime_error naming the file when it cannot be read ("FILE: cannot read the
// token (its first line)") or the line is empty ("FILE: the first line is empty, not a
// token").
std::string readTokenFile(const std::string& path);

// readTokenFile's rule on a file's text already read: its first line's token, blanks around it
// removed; throws std::runtime_error "PATH: the first line is empty, not a token".
std::string firstLineToken(const std::string& path, std::string_view text);

// A Control the daemon answered with ok: false; what() is the daemon's text.
class ControlRefused : public std::runtime_error {
public:
    explicit ControlRefused(v1::ControlReply reply);
    const v1::ControlReply& reply() const { return reply_; }

private:
    v1::ControlReply reply_;
};

// One Ping's round trip: the daemon's CLOCK_MONOTONIC minus this host's std::chrono::
// steady_clock (which is CLOCK_MONOTONIC on Linux), from the round trip's midpoint.
struct ClockOffset {
    std::int64_t offset_ns = 0;
    std::int64_t round_trip_ns = 0;
};

class Client {
public:
    Client();
    ~Client();
    Client(const Client&) = delete;
    Client& operator=(const Client&) = delete;

    // Connects and completes the handshake ("tcp://HOST:PORT", "tls://HOST:PORT",
    // "unix:PATH"). Throws std::runtime_error with what went wrong (refused, timeout, a
    // certificate refused, Goodbye and its text).
    void connect(std::string_view endpoint, const Options& options = {});
    // Same endpoint and options again, after a loss.
    void reconnect();
    void close();
    bool connected() const;

    const v1::Welcome& welcome() const;

    // Next server message. false: closed (see goodbye()) or timeout (connected() stays
    // true). A negative timeout waits forever. `raw` gets the delimited bytes if asked.
    // LATEST without `raw`: the newest frame read so far (Options::conflate_latest).
    bool next(v1::ServerMessage& out,
              std::chrono::milliseconds timeout = std::chrono::milliseconds(-1),
              std::string* raw = nullptr);

    void send(const v1::ClientMessage& message);

    // Every object of the scene, kept from every frame read (those conflation or control()
    // dropped included), as of the newest frame read: the one next() returned last, or one
    // read after it while control() or ping() waited. current() false: a change was missed,
    // and the Client has asked the daemon (SceneRequest, once) for the whole scene, which its
    // next frame brings. Empty when the subscription's frames carry no objects.
    const KeptScene& scene() const;

    // Sends a Control (with Options::auth_token unless it has a token) and waits for its
    // reply, which it returns whatever it says. Frames read meanwhile are dropped (the
    // stream's next frame is newer); events and other replies wait for next(), so a client
    // that only asks (a status every second) reads them now and then (next() with a zero
    // timeout), or the events it never reads are kept (a scene_changed is the whole scene). Throws
    // std::runtime_error when no reply comes within `timeout` or the connection ends.
    v1::ControlReply control(v1::Control control,
                             std::chrono::milliseconds timeout = std::chrono::milliseconds(5000));
    // Round trip, waiting as control() does.
    v1::Pong ping(std::chrono::milliseconds timeout = std::chrono::milliseconds(5000));
    // ping() as a clock offset.
    ClockOffset clockOffset(std::chrono::milliseconds timeout = std::chrono::milliseconds(5000));

    // One Control each, as control() sends it; the daemon's state once it is applied.
    // Throw ControlRefused with the daemon's text when it refuses (not authorised, a value
    // out of range, a replay running), std::runtime_error as control() does.
    v1::Status status();
    // A numeric parameter (PARAMETER_MU_MAX, _KT, _KR, _T_DURABLE, ...); `object_id`: the
    // mu_max of that object alone.
    v1::Status setParameter(v1::Parameter parameter, double value,
                            std::optional<int> object_id = std::nullopt);
    // The parameters whose values are names: PARAMETER_MODE, _WEIGHTING, _MU_OVER, _TORSOR,
    // _TRACKER_FILTER (minor 7: TRACKER_FILTER_ONE_EURO turns the tracker filter on).
    v1::Status setParameter(v1::Mode mode);
    v1::Status setParameter(v1::MomentWeighting weighting);
    v1::Status setParameter(v1::MuOver mu_over);
    v1::Status setParameter(v1::Torsor torsor);
    v1::Status setParameter(v1::TrackerFilter filter);
    // Replaces the whole scene.
    v1::Status loadScene(const std::vector<v1::Object>& objects);
    // Drops every contact and grasp.
    v1::Status resetContacts();
    // Takes `pose` from the glove's current reading (CALIBRATION_POSE_DEFAULTS: back to the
    // layout's defaults); the calibration now in force. `hand`: whose glove, on a daemon that
    // drives two (protocol minor 9; 0, the first, is what a daemon before it calibrates).
    v1::GloveCalibration calibrate(v1::CalibrationPose pose, std::uint32_t hand = 0);

    // The Goodbye that ended the connection, if the server said one.
    const std::optional<v1::Goodbye>& goodbye() const;

private:
    struct Impl;
    // tests/client_seam: hostile bytes and other protocol majors for the daemon's tests.
    // Declared here, defined there alone; not part of what is installed.
    friend struct TestSeam;
    std::unique_ptr<Impl> impl_;
};

} // namespace handd::client
