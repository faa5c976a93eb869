// handd-web's side of handd: the client library on two threads, frames (and their scene) and
// events on one, the daemon's status once a second on the other; reconnecting after a loss.
#pragma once

#include <atomic>
#include <string>
#include <thread>

#include "clients/web/core/outbox.hpp"

namespace handd::web {

// Called on the source's threads: an implementation hands the messages to its own.
class SourceSink {
public:
    virtual ~SourceSink() = default;
    virtual void onWelcome(PayloadPtr welcome) = 0;
    // Each null unless wants() said true of its channel when the frame was read.
    virtual void onFrame(PayloadPtr frame, PayloadPtr scene) = 0;
    virtual void onEvent(PayloadPtr event) = 0;
    virtual void onStatus(PayloadPtr status) = 0;
    virtual void onLink(bool connected, const std::string& what) = 0;
    // Whether a viewer would take a message of `channel` (Frame or Scene) at `now_ns`
    // (steady_clock): the source builds a frame's messages only then, so that a large scene's
    // frames cost what the viewers are sent, not what handd ticks.
    virtual bool wants(Channel channel, std::int64_t now_ns) const = 0;
};

// How the source reaches a handd beyond its Unix socket: the read token a daemon with
// read_token_file wants (sent in each Hello), and the CA file of a tls:// endpoint.
struct SourceAccess {
    std::string read_token;
    std::string tls_ca_file; // empty: the system's trust store
};

class Source {
public:
    // The frames are LATEST at every tick (the newest frame each read, never a backlog):
    // the gateway's subscribers then take what their rate and link allow (docs/web.md).
    // `status_token`: the daemon's control token, for the status thread's StatusRequest (a TCP
    // peer or another user's needs it); its only use.
    Source(std::string endpoint, std::string status_token, SourceSink& sink,
           SourceAccess access = {});
    ~Source(); // stops and joins both threads
    Source(const Source&) = delete;
    Source& operator=(const Source&) = delete;

private:
    void frames();
    void status();
    bool sleepUnlessStopped(int ms);

    std::string endpoint_, status_token_;
    SourceAccess access_;
    SourceSink& sink_;
    std::atomic<bool> stop_{false};
    std::thread frames_, status_;
};

} // namespace handd::web
