// What the server is told at start: where to listen, its limits, its authorisation.
#pragma once

#include <chrono>
#include <cstddef>
#include <string>
#include <vector>

#include "wire/endpoint.hpp"

namespace handd::server {

// A listening socket made by someone else, systemd's socket activation: the server accepts
// on it as it is, and leaves its path alone at stop (its maker owns it).
struct InheritedListener {
    int fd = -1;
    wire::Endpoint endpoint; // what it is: a Unix one's peers are checked like any Unix peer's
};

struct ServerConfig {
    std::vector<wire::Endpoint> listen;
    // Accepted on besides `listen`; the server owns (and closes) the fds.
    std::vector<InheritedListener> inherited;
    std::size_t max_message_bytes = 64 * 1024;     // largest client message read; more drops it
    std::chrono::milliseconds write_timeout{2000}; // a write pending longer drops the client
    std::size_t every_frame_queue = 4096; // frames a logger session may lag before losing some
    std::size_t max_clients = 256;
    // Empty: only Unix-socket peers with the daemon's uid (or root) may send Control.
    // Set: any peer presenting it in Control.auth_token may too.
    std::string auth_token;
    int io_threads = 1; // shards of sessions, each with its own io thread
    // A tick's frame writes go out in one io_uring submission per shard (sendmsg each when
    // false, or when the kernel refuses io_uring).
    bool io_uring = true;
};

} // namespace handd::server
