// What the server is told at start: where to listen, its limits, its authorisation.
#pragma once

#include <chrono>
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "wire/endpoint.hpp"

namespace handd::server {

class TlsContext;

// A listening socket made by someone else, systemd's socket activation: the server accepts
// on it as it is, and leaves its path alone at stop (its maker owns it).
struct InheritedListener {
    int fd = -1;
    wire::Endpoint endpoint; // what it is: a Unix one's peers are checked like any Unix peer's
};

// Every limit here is a [server] key of the config file (daemon/app/options.cpp reads these
// defaults and bounds each key); docs/configuration.md lists them.
struct ServerConfig {
    std::vector<wire::Endpoint> listen;
    // Accepted on besides `listen`; the server owns (and closes) the fds.
    std::vector<InheritedListener> inherited;
    // Largest message read from a peer not (yet) authorised for Control; more drops it.
    std::size_t max_message_bytes = 64 * 1024;
    // Largest message from an authorised peer: room for the largest scene (16,384 objects of
    // at most ~160 encoded bytes each, 2.5 MiB) with margin.
    std::size_t max_control_message_bytes = 4 * 1024 * 1024;
    std::chrono::milliseconds write_timeout{2000}; // a socket taking no byte this long: dropped
    // SO_SNDBUF of each client socket; 0 leaves the kernel's autotuning (up to tcp_wmem's
    // maximum, several MB per slow client, outside the frame budget).
    std::size_t send_buffer_bytes = 0;
    std::size_t every_frame_queue = 4096; // frames a logger session may lag before losing some
    // Bytes of frames one session may pin (queued and in flight): past it the oldest frames
    // go (EVERY_FRAME), told by FramesDropped.
    std::size_t session_queue_bytes = 4u << 20;
    // Bytes of frames all sessions together may pin (each session charged the full size of
    // every buffer it holds, shared or not: an over-estimate of what is really held).
    std::size_t queued_bytes_budget = 64u << 20;
    // A session that keeps losing frames this long without catching up gets
    // Goodbye(SLOW_CONSUMER).
    std::chrono::milliseconds slow_consumer_timeout{10'000};
    // A LATEST session that has had a frame due and written none for this long reads nothing:
    // Goodbye(SLOW_CONSUMER). Long, so that a renderer paused (a debugger, a laptop lid) is
    // kept; an EVERY_FRAME one that reads nothing is dropped by write_timeout.
    std::chrono::milliseconds latest_unread_timeout{30'000};
    // No Hello this long after accept: Goodbye(TIMEOUT).
    std::chrono::milliseconds handshake_timeout{2000};
    // A message whose bytes have trickled in for this long without completing: Goodbye(TIMEOUT).
    std::chrono::milliseconds partial_message_timeout{5000};
    std::size_t max_clients = 256;     // all endpoints together
    std::size_t max_tcp_clients = 192; // TCP peers together
    std::size_t max_unix_clients = 64; // Unix-socket peers together, the reserved ones included
    // Of the Unix and overall budgets, the last slots only for peers of the daemon's uid or
    // root (handctl always gets in).
    std::size_t own_uid_reserved = 8;
    // Sessions from one IP address (TCP) or one uid (Unix); the daemon's uid and root exempt.
    std::size_t max_clients_per_peer = 32;
    // Refused Controls from one peer beyond which its refusals are answered only after
    // auth_backoff (doubling per further refusal, up to 16 times it).
    int auth_failures_free = 5;
    std::chrono::milliseconds auth_backoff{250};
    // Pongs waiting per session; a Ping beyond them is not answered (counted).
    std::size_t max_queued_pongs = 16;
    // Empty: only Unix-socket peers with the daemon's uid (or root) may send Control.
    // Set: any peer presenting it in Control.auth_token may too. Both tokens are the start's:
    // Server::setTokens replaces them at run time (a reload), for the checks made after it.
    std::string auth_token;
    // Empty: streaming needs no token. Set: a TCP client beyond loopback (every TCP client
    // with require_read_token) must present it, or the control token, in Hello.read_token,
    // or is sent Goodbye(UNAUTHORISED). Unix-socket peers never need it.
    std::string read_token;
    bool require_read_token = false;
    // The PEM files of the tls:// listeners: certificate chain, its private key. Their names
    // only: daemon/app reads and checks them at configuration time and gives `tls`.
    std::string tls_cert_file;
    std::string tls_key_file;
    // Set: the tls:// listeners ask every client for a certificate chaining to this CA (PEM)
    // and refuse one without (mutual TLS). Empty: none is asked for.
    std::string tls_client_ca_file;
    // The tls:// listeners' context, made from those files; needed with a tls:// endpoint.
    // Server::setTls replaces it at run time for the handshakes that start after.
    std::shared_ptr<TlsContext> tls;
    int io_threads = 1; // shards of sessions, each with its own io thread
    // SCHED_FIFO priority of the io threads (0: normal scheduling). Below the loop's 20, so a
    // tick never waits for a fan-out; above every normal process, so 64 local renderers
    // cannot hold a frame back for a scheduler slice (docs/performance-load.md).
    int io_realtime_priority = 10;
    // A tick's frame writes go out in one io_uring submission per shard (sendmsg each when
    // false, or when the kernel refuses io_uring).
    bool io_uring = true;
};

} // namespace handd::server
