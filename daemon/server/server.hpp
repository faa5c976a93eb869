// The socket server: acceptors, sessions and the fan-out of frames and events to clients.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>

#include "daemon/server/server_config.hpp"
#include "handd/v1/handd.pb.h"
#include "wire/framing.hpp"

namespace handd::server {

// What the server asks of the daemon: set where the daemon is put together (daemon/app, the
// one place that knows the runtime). `control` is called on the server's worker thread, one
// call at a time; `welcome` on a thread of its own (WelcomeQueue), so it may run while a
// control does, and while the daemon's other threads run.
struct DaemonHooks {
    // Hand model, scene, params, tick rate and clocks; the server fills session_id and
    // subscription.
    std::function<v1::Welcome()> welcome;
    // An authorised command, and when its session read it (monotonic ns). For StatusRequest
    // the server adds status.server itself.
    std::function<v1::ControlReply(const v1::Control&, std::int64_t received_ns)> control;
};

// A Unix socket refused at start for its folder (its owner or mode would let another user
// replace the socket): a configuration error, the daemon exits as for one.
class UnsafeSocketFolder : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};
// The Unix socket's mode: the daemon's uid and group may connect (the packaged service's
// group `handd`, docs/service.md), others not; its folder's, when the daemon makes it.
inline constexpr unsigned kSocketMode = 0660;
inline constexpr unsigned kSocketFolderMode = 0750;

struct ServerStats {
    std::size_t clients = 0;
    std::uint64_t frames_published = 0;
    std::uint64_t frames_sent = 0;      // frame messages written, all sessions
    std::uint64_t frames_dropped = 0;   // EVERY_FRAME overflow losses, all sessions
    std::uint64_t frames_conflated = 0; // LATEST frames replaced before they were sent
    std::uint64_t frames_encoded = 0;   // encodings made, whole frames and subsets, all shards
    // Of them, frames with every object written from a shard's mirror of the scene: sessions'
    // first frames, after a SceneRequest, every frame of a session before minor 8 (once per
    // publication and contents, whatever the number of sessions).
    std::uint64_t frames_complete = 0;
    std::uint64_t scene_requests = 0; // SceneRequest messages read, all sessions
    // An io thread's mirror of the objects caught up with the loop's, the frames it skipped
    // (none of its sessions wanted them) or lost (it fell a whole hand-off ring behind).
    std::uint64_t object_resyncs = 0;
    // Frames an io thread was not woken for, none of its sessions wanting them (its sessions'
    // display rates, or none streaming), summed over the io threads.
    std::uint64_t frames_skipped = 0;
    std::uint64_t writes_deferred = 0; // writes a full socket took in part; Asio finished them
    std::string write_path;            // "io_uring" on every shard, else "sendmsg"
    std::uint64_t bytes_sent = 0;
    std::uint64_t control_refused = 0;
    std::uint64_t accepted = 0;
    std::uint64_t pings_unanswered = 0; // beyond ServerConfig::max_queued_pongs
    std::size_t queued_bytes = 0;       // frame bytes sessions hold, against the budget
    std::size_t queued_bytes_budget = 0;
    std::map<std::string, std::uint64_t> disconnects; // by reason name
    // How long after its tick each frame's writes were all issued, over the last second
    // (daemon/server/write_timing.hpp), the slowest io thread's; written_frames 0: no frame
    // went to any client in the last two seconds.
    std::uint64_t written_frames = 0;
    std::int64_t written_p99_ns = 0, written_max_ns = 0;
};

class Server {
public:
    Server(ServerConfig config, DaemonHooks hooks);
    ~Server(); // stops
    Server(const Server&) = delete;
    Server& operator=(const Server&) = delete;

    // Binds every endpoint and starts the io thread(s). Throws std::runtime_error naming
    // the endpoint when one cannot be bound.
    void start();
    // Says Goodbye(SHUTDOWN) to every client, closes everything, joins the threads.
    void stop();

    // From the loop thread, once per tick. Never blocks on a client; hands
    // off to the io threads, which encode the frame only for the sessions it is due to.
    // The frame must not change after this.
    void publish(std::shared_ptr<const v1::Frame> frame);
    // Device, grasp events: to every session. Any thread.
    void publishEvent(const v1::Event& event);
    // An event already encoded (a delimited ServerMessage, as encodeServerMessage writes it):
    // the SceneChanged of a large scene, made off the loop. Any thread.
    void publishEncoded(wire::SharedBytes bytes);

    ServerStats stats() const;

    // Bound endpoints as they ended up (a TCP port 0 becomes the real one).
    std::vector<wire::Endpoint> boundEndpoints() const;

    // A reload's new tokens (empty: none, as at start), from any thread. Every check after
    // it uses them: each Control's auth_token, each Hello's read_token. A session that
    // already streams keeps streaming (its read token was checked at its Hello); one that
    // sent Controls with the old control token has its next Control refused.
    void setTokens(std::string auth_token, std::string read_token);
    // A reload's new TLS context, from any thread: the handshakes that start after it use
    // it; sessions already made keep theirs. False (and nothing done) when no tls://
    // listener runs.
    bool setTls(std::shared_ptr<TlsContext> tls);

    class Impl;

private:
    std::unique_ptr<Impl> impl_;
};

} // namespace handd::server
