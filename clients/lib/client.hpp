// A blocking handd client: connect, Hello -> Welcome, read frames/events, ping, control.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "handd/v1/handd.pb.h"
#include "wire/endpoint.hpp"
#include "wire/version.hpp"

namespace handd::client {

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
    // LATEST: ask for a paced subscription (protocol minor 4): the server writes a frame only
    // once next() has returned the one before (next() says FrameRead for each frame it
    // returns), so at most one frame is ever on its way, over any network, and after a stall
    // the first frame read is one the server wrote at its first tick after the last read.
    // It costs the server a read per frame: on loopback, where conflate_latest already keeps
    // the client on the newest frame, it bought no lower age (docs/performance-load.md), so it
    // is off by default. A server of minor 3 or older echoes no `paced`: frames come unpaced.
    bool pace_latest = false;
    // SO_RCVBUF of a LATEST subscription's TCP socket, set before connecting; 0: the kernel's.
    // Small ones (8 KiB) made loopback TCP drop and retransmit at 1 kHz: conflate instead.
    int latest_receive_buffer_bytes = 0;
    std::chrono::milliseconds timeout{5000}; // connect and handshake
    std::size_t max_message_bytes = 16 * 1024 * 1024;
    std::uint32_t protocol_major = 1; // tests override it to check the refusal
};

// "" means the default TCP endpoint (tcp://127.0.0.1:7464).
wire::Endpoint parseEndpoint(std::string_view text);

// The subscription a Hello carries for `options`: its subscription, with the default
// max_rate_hz and pace_latest applied to a LATEST one.
v1::Subscription helloSubscription(const Options& options);

// The protocol minor this library speaks (wire/version.hpp).
using wire::kProtocolMinor;

class Client {
public:
    Client();
    ~Client();
    Client(const Client&) = delete;
    Client& operator=(const Client&) = delete;

    // Connects and completes the handshake. Throws std::runtime_error with what went
    // wrong (refused, timeout, Goodbye and its text).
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
    // Frames next() skipped for a newer one already read (Options::conflate_latest).
    std::uint64_t framesConflated() const;

    void send(const v1::ClientMessage& message);
    void sendRaw(std::string_view bytes); // for tests of hostile input

    // Sends a Control and waits for its reply; other messages meanwhile are discarded.
    v1::ControlReply control(v1::Control control,
                             std::chrono::milliseconds timeout = std::chrono::milliseconds(5000));
    // Round trip; other messages meanwhile are discarded.
    v1::Pong ping(std::chrono::milliseconds timeout = std::chrono::milliseconds(5000));

    // The Goodbye that ended the connection, if the server said one.
    const std::optional<v1::Goodbye>& goodbye() const;

    class Impl;

private:
    std::unique_ptr<Impl> impl_;
};

} // namespace handd::client
