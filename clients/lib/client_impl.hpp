// The client's connection state and reads, behind Client (clients/lib's own, not installed).
#pragma once

#include <chrono>
#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <asio/generic/stream_protocol.hpp>
#include <asio/io_context.hpp>

#include "clients/lib/tls_link.hpp"
#include "handd/client.hpp"
#include "handd/scene.hpp"
#include "wire/endpoint.hpp"
#include "wire/framing.hpp"
#include "wire/version.hpp"

namespace handd::client {

// The public header states the version for users who never see wire/: it must be the tree's.
static_assert(kProtocolMajor == wire::kProtocolMajor && kProtocolMinor == wire::kProtocolMinor,
              "include/handd/client.hpp and wire/version.hpp disagree on the protocol version");

inline bool latestDelivery(const v1::Subscription& s) {
    return s.delivery() != v1::DELIVERY_EVERY_FRAME && !s.no_frames();
}

// "" means the default TCP endpoint (tcp://127.0.0.1:7464).
wire::Endpoint parseEndpoint(std::string_view text);

struct Client::Impl {
    using Protocol = asio::generic::stream_protocol;

    asio::io_context io;
    std::unique_ptr<Protocol::socket> socket;
    std::unique_ptr<TlsLink> tls; // tls:// endpoints: every byte through it
    std::string endpoint;
    Options options;
    std::uint32_t protocol_major = kProtocolMajor; // others only through the test seam
    std::uint32_t protocol_minor = kProtocolMinor;
    v1::Welcome welcome;
    std::optional<v1::Goodbye> goodbye;
    std::unique_ptr<wire::DelimitedReader> reader;
    std::uint64_t next_request = 1;
    std::deque<v1::ServerMessage> lookahead; // read, not yet returned by next()
    bool conflating = false;                 // LATEST and conflate_latest, from the handshake on
    bool pacing = false; // the Welcome's subscription is paced: FrameRead after each frame
    // The objects of every frame read, dropped ones included (scene.hpp); only when the
    // subscription's frames carry objects.
    KeptScene scene;
    bool keeping_scene = false;
    bool scene_requested = false; // since the table lost track: once until a COMPLETE frame

    // A frame next() hands out: with every object (Options::complete_objects), or as a delta
    // on the frame it handed out before, those it never handed out (conflated, or read while
    // a control waited) folded in.
    void handOut(v1::Frame& frame);
    void resetScene(); // a new session
    // The frame the caller's message holds from the call before, taken out of it before the
    // next message is parsed into it (a parse deletes it): its ObjectFrames, a whole scene
    // with complete_objects, are what handOut() fills the next frame's objects into, so that
    // no frame allocates and frees the scene again. Given back when next() reads nothing.
    // Frames of a few objects are left to the parse.
    bool keepHandedFrame(v1::ServerMessage& out);
    void giveBackHandedFrame(v1::ServerMessage& out);

    void open(const wire::Endpoint& ep);
    void handshake();
    void send(std::string_view bytes);

    bool next(v1::ServerMessage& out, std::chrono::milliseconds timeout, std::string* raw);

    // Control and Ping (client.cpp): send, then read until the reply.
    v1::ControlReply control(v1::Control control, std::chrono::milliseconds timeout);
    v1::Pong ping(std::int64_t client_time_ns, std::chrono::milliseconds timeout);
    // control() with reply_timeout that throws ControlRefused for ok: false.
    v1::ControlReply command(v1::Control control);

private:
    bool nextUnpaced(v1::ServerMessage& out, std::chrono::milliseconds timeout, std::string* raw);
    bool nextMessage(v1::ServerMessage& out, std::chrono::milliseconds timeout, std::string* raw);
    bool nextNewest(v1::ServerMessage& out, std::chrono::milliseconds timeout);
    void parse(std::string_view bytes, v1::ServerMessage& out);
    bool waitReadable(std::chrono::milliseconds timeout);
    bool drainSocket();
    // What the connection has now, at most `size` bytes: > 0, 0 none yet, -1 ended.
    long readNow(char* into, std::size_t size);
    void writeAll(std::string_view bytes, std::error_code& ec);
    void dropSocket();
    void frameRead(std::uint64_t seq);
    // Every frame read goes through one of these, in the order they came.
    void observe(const v1::Frame& frame);
    void observeUnparsed(std::string_view frame_message);
    void requestScene();
    void sendQuietly(const v1::ClientMessage& message);
    v1::Frame scan_frame_;
    std::string scan_bytes_;
    // Since the last frame handed out: the frames observed, the positions in `scene` their
    // CHANGED objects took, whether one replaced the scene.
    int observed_since_handout_ = 0;
    std::vector<int> changed_since_handout_;
    bool replaced_since_handout_ = false;
    std::uint64_t handed_out_seq_ = 0;
    std::unique_ptr<v1::Frame> handed_frame_; // keepHandedFrame()'s
    template <typename Wanted>
    v1::ServerMessage awaitReply(std::chrono::milliseconds timeout, Wanted wanted,
                                 const char* what);
};

} // namespace handd::client
