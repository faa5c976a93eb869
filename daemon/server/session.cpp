// One client connection, its input side: reading, deadlines, handshake, ping, control.
#include "daemon/server/session.hpp"

#include <algorithm>
#include <chrono>
#include <system_error>

#include "daemon/log/log.hpp"
#include "daemon/server/peer_credentials.hpp"
#include "os/clock.hpp"

namespace handd::server {

namespace {

constexpr int kMaxControlsPending = 4; // per session, in the daemon's hands
// A half-closed peer's replies are owed this long at most (a control takes 2 s at most).
constexpr std::chrono::milliseconds kHalfClosedDeadline{10000};
// A rate-limited refusal is held at most this long (a limit of one a second at the least).
constexpr std::uint32_t kMaxRetryHoldMs = 1000;

wire::SharedBytes replyBytes(v1::ControlReply reply) {
    v1::ServerMessage m;
    *m.mutable_control_reply() = std::move(reply);
    return encodeServerMessage(m);
}

v1::ControlReply errorReply(std::uint64_t request_id, std::string text) {
    v1::ControlReply r;
    r.set_request_id(request_id);
    r.set_ok(false);
    r.set_message(std::move(text));
    return r;
}

void fillServerStatus(const ServerStats& s, v1::ServerStatus& out) {
    out.set_clients(static_cast<std::uint32_t>(s.clients));
    out.set_frames_sent(s.frames_sent);
    out.set_frames_dropped(s.frames_dropped);
    out.set_control_refused(s.control_refused);
    out.set_bytes_sent(s.bytes_sent);
    out.set_writes_deferred(s.writes_deferred);
    out.set_write_path(s.write_path);
    out.set_queued_bytes(s.queued_bytes);
    out.set_queued_bytes_budget(s.queued_bytes_budget);
    out.set_pings_unanswered(s.pings_unanswered);
    out.set_frames_conflated(s.frames_conflated);
    for (const auto& [k, v] : s.disconnects)
        (*out.mutable_disconnects())[k] = v;
}

} // namespace

Session::Session(Socket socket, SessionContext& shard, std::uint64_t id, PeerKey peer_key,
                 std::string peer, std::shared_ptr<TlsContext> tls)
    : socket_(std::move(socket))
    , shard_(shard)
    , server_(shard.state())
    , config_(server_.config)
    , id_(id)
    , peer_key_(std::move(peer_key))
    , peer_(std::move(peer))
    , trusted_(peer_key_.unix_peer && peer_key_.own)
    , reader_(trusted_ ? config_.max_control_message_bytes : config_.max_message_bytes)
    , deadline_timer_(socket_.get_executor())
    , account_(server_.budget)
    , write_timer_(socket_.get_executor())
    , linger_timer_(socket_.get_executor()) {
    if (tls) {
        tls_context_ = std::move(tls);
        tls_ = std::make_unique<TlsStream>(socket_, *tls_context_);
    }
}

void Session::refuse(std::string text) {
    if (!tls_)
        return goodbye(v1::GOODBYE_REASON_SERVER_FULL, text, DisconnectReason::ServerFull);
    refusal_ = std::move(text);
    start();
}

// A TLS session's handshake runs under the handshake deadline, as the Hello does.
void Session::start() {
    updateDeadline(false);
    if (!tls_)
        return doRead();
    tls_->handshake([self = shared_from_this()](std::error_code ec) { self->onTlsHandshake(ec); });
}

// A peer that does not speak TLS (or trusts another certificate) is refused here: counted
// as tls_failed, logged once per connection, at the rate the server log allows.
void Session::onTlsHandshake(std::error_code ec) {
    if (closed_)
        return;
    if (ec) {
        log::server().warn("client {} ({}): TLS handshake failed: {}", id_, peer_,
                           TlsStream::describe(ec));
        return close(DisconnectReason::TlsFailed);
    }
    tls_ready_ = true;
    if (refusal_)
        return goodbye(v1::GOODBYE_REASON_SERVER_FULL, *refusal_, DisconnectReason::ServerFull);
    doRead();
}

// ---------------------------------------------------------------- reading

void Session::doRead() {
    reading_ = true;
    auto done = [self = shared_from_this()](std::error_code ec, std::size_t n) {
        self->onRead(ec, n);
    };
    if (tls_)
        tls_->readSome(asio::buffer(read_buf_), std::move(done));
    else
        socket_.async_read_some(asio::buffer(read_buf_), std::move(done));
}

void Session::onRead(std::error_code ec, std::size_t n) {
    reading_ = false;
    if (closed_)
        return;
    if (ec) {
        if (closing_)
            return close(close_reason_);
        // A shut sending side (EOF) may still read: it is owed its replies.
        if (ec == asio::error::eof)
            return onPeerShut();
        const bool reset = ec == asio::error::connection_reset;
        if (!reset)
            log::server().info("client {} ({}): read error: {}", id_, peer_,
                               tls_ ? TlsStream::describe(ec) : ec.message());
        return close(reset ? DisconnectReason::PeerClosed : DisconnectReason::ReadError);
    }
    // After Goodbye, input is drained unread until the peer closes.
    if (!closing_) {
        reader_.append(read_buf_.data(), n);
        processInput();
    }
    resumeReading();
}

// While a session has its in-flight Controls, its input waits in the socket: a peer that
// sends faster than it is answered is slowed to the answers' pace, not queued for.
bool Session::inputPaused() const {
    return !closing_ && controls_pending_ >= kMaxControlsPending;
}

void Session::resumeReading() {
    if (!closed_ && !reading_ && !peer_shut_ && !inputPaused())
        doRead();
}

// EOF: what the peer sent before it is still answered (the Welcome, replies held or in the
// daemon's hands, input waiting behind them) and written; then the session closes. Frames
// stop: they are not asked for, and would keep the lane busy. A peer that never reads what
// it is owed is closed by the write timeout, or by this deadline.
void Session::onPeerShut() {
    peer_shut_ = true;
    if (endedInsideAMessage())
        return;
    if (owesNothing())
        return close(DisconnectReason::PeerClosed);
    // A deadline already running (the handshake's) is never stretched to this one.
    if (!deadline_armed_)
        armDeadline(kHalfClosedDeadline,
                    "half-closed and its replies still owed after " +
                        std::to_string(kHalfClosedDeadline.count()) + " ms",
                    DisconnectReason::PeerClosed);
    maybeWrite();
}

// After EOF the bytes left in the reader, once it has taken every message it may (its input
// not paused), are a message that can never complete: a truncated one, refused as malformed
// at once rather than waited for. It said Goodbye then.
bool Session::endedInsideAMessage() {
    if (!peer_shut_ || closing_ || closed_ || inputPaused() || reader_.buffered() == 0)
        return false;
    goodbye(v1::GOODBYE_REASON_MALFORMED,
            "input ended inside a message (" + std::to_string(reader_.buffered()) +
                " bytes of it came)",
            DisconnectReason::Malformed);
    return true;
}

// Before its Hello a peer is owed nothing: no Welcome will come, and a Pong never precedes it.
bool Session::owesNothing() const {
    if (!hello_seen_)
        return !writing_;
    return !welcome_pending_ && controls_pending_ == 0 && reader_.buffered() == 0 &&
           control_.empty() && pongs_.empty() && !writing_;
}

void Session::processInput() {
    bool completed = false;
    while (!closing_ && !closed_ && !inputPaused()) {
        std::string_view message;
        const auto status = reader_.next(message);
        if (status == wire::ReadStatus::NeedMore)
            break;
        if (status != wire::ReadStatus::Message) {
            const std::size_t limit =
                trusted_ ? config_.max_control_message_bytes : config_.max_message_bytes;
            onInput(framingError(status, reader_.declaredLength(), limit));
            break;
        }
        completed = true;
        onInput(decodeClientMessage(message, hello_seen_));
    }
    updateDeadline(completed);
}

void Session::onInput(ClientInput input) {
    switch (input.kind) {
    case ClientInput::Kind::Refused:
        return goodbye(input.reason, input.text, input.why);
    case ClientInput::Kind::Hello:
        return onHello(input.message.hello());
    case ClientInput::Kind::Ping:
        return onPing(input.message.ping());
    case ClientInput::Kind::FrameRead:
        return onFrameRead(input.message.frame_read().seq());
    case ClientInput::Kind::SceneRequest:
        return onSceneRequest();
    case ClientInput::Kind::Control:
        // Moved, not copied: a scene load holds up to 16,384 objects.
        return onControl(std::move(*input.message.mutable_control()), input.reply_error);
    case ClientInput::Kind::Ignored:
        // A message of a newer minor version: ignored, so such clients still work.
        log::server().debug("client {}: ignoring an unknown message", id_);
        return;
    }
}

// Before Hello the handshake deadline runs; after it, a deadline runs from the first byte of
// each message until it completes, so a peer dripping bytes cannot hold a slot forever.
void Session::updateDeadline(bool completed_one) {
    if (peer_shut_)
        return; // the half-close deadline runs
    const ServerConfig& c = config_;
    if (closing_ || closed_ || inputPaused()) {
        ++deadline_generation_;
        deadline_armed_ = false;
        deadline_timer_.cancel();
        return;
    }
    if (!hello_seen_) {
        if (!deadline_armed_)
            armDeadline(c.handshake_timeout,
                        "no Hello within " + std::to_string(c.handshake_timeout.count()) + " ms",
                        DisconnectReason::HandshakeTimeout);
        return;
    }
    if (reader_.buffered() == 0) {
        ++deadline_generation_;
        deadline_armed_ = false;
        deadline_timer_.cancel();
        return;
    }
    if (!deadline_armed_ || completed_one)
        armDeadline(c.partial_message_timeout,
                    "a message still incomplete after " +
                        std::to_string(c.partial_message_timeout.count()) + " ms",
                    DisconnectReason::PartialMessageTimeout);
}

void Session::armDeadline(std::chrono::milliseconds after, std::string text, DisconnectReason why) {
    const auto generation = ++deadline_generation_;
    deadline_armed_ = true;
    deadline_timer_.expires_after(after);
    deadline_timer_.async_wait(
        [self = shared_from_this(), generation, text = std::move(text), why](std::error_code ec) {
            if (ec || self->closed_ || self->deadline_generation_ != generation)
                return;
            self->deadline_armed_ = false;
            self->goodbye(v1::GOODBYE_REASON_TIMEOUT, text, why);
        });
}

// A read token applies to TCP peers beyond loopback, or to every TCP peer when required.
bool Session::needsReadToken() const {
    if (server_.tokens.get()->read.empty() || peer_key_.unix_peer)
        return false;
    return config_.require_read_token || !peer_key_.loopback;
}

void Session::onHello(const v1::Hello& hello) {
    hello_seen_ = true;
    name_ = hello.client_name();
    const std::shared_ptr<const Tokens> tokens = server_.tokens.get(); // as a reload last set
    if (needsReadToken() && !tokenMatches(hello.read_token(), tokens->read) &&
        (tokens->auth.empty() || !tokenMatches(hello.read_token(), tokens->auth)))
        return goodbye(v1::GOODBYE_REASON_UNAUTHORISED,
                       hello.read_token().empty()
                           ? "this daemon streams to this address only with its read token "
                             "(server.read_token_file; clients: --read-token-file)"
                           : "wrong read token",
                       DisconnectReason::Unauthorised);
    sub_ = fromHello(hello.subscription());
    deltas_ = hello.protocol_minor() >= kDeltasMinor;
    log::server().info("client {} ({}) '{}': hello, decimation {}, {}{}{}{}", id_, peer_, name_,
                       sub_.decimation, sub_.every_frame ? "every frame" : "latest",
                       sub_.max_rate_hz > 0 ? " at most " + std::to_string(sub_.max_rate_hz) + " Hz"
                                            : std::string(),
                       sub_.paced ? ", paced by its reads" : "",
                       sub_.no_frames ? ", no frames" : "");
    if (sub_.every_frame)
        every_.emplace(account_, config_.every_frame_queue, config_.session_queue_bytes,
                       sub_.decimation, deltas_);
    else if (!sub_.no_frames) {
        latest_.emplace(account_, sub_.max_rate_hz, id_, sub_.paced);
        limitKernelQueue();
    }
    welcome_pending_ = true;
    auto self = shared_from_this();
    auto gone = [self] { return self->gone_.load(std::memory_order_relaxed); };
    auto build = [self] {
        if (self->gone_.load(std::memory_order_relaxed))
            return; // closed as its turn came: no scene is serialised for a peer gone
        v1::ServerMessage m;
        try {
            *m.mutable_welcome() = self->server_.hooks.welcome();
        } catch (const std::exception& e) {
            log::server().error("welcome() failed: {}", e.what());
        }
        auto& w = *m.mutable_welcome();
        w.set_session_id(self->id_);
        *w.mutable_subscription() = toProto(self->sub_);
        auto bytes = encodeServerMessage(m);
        asio::post(self->socket_.get_executor(), [self, bytes = std::move(bytes)]() mutable {
            if (self->closing_ || self->closed_)
                return;
            // First in the lane: replies, pongs and events that came meanwhile follow it.
            self->welcome_pending_ = false;
            self->control_.push_front(std::move(bytes));
            self->startStreaming();
            self->maybeWrite();
            if (self->peer_shut_ && self->owesNothing())
                self->close(DisconnectReason::PeerClosed);
        });
    };
    server_.welcomes.submit(peer_key_.key, {std::move(gone), std::move(build)});
}

// A burst of Pings is answered up to the pongs that may wait; the rest are not answered
// (counted), so a client that pings faster than it reads never fills its reply lane.
void Session::onPing(const v1::Ping& ping) {
    if (pongs_.size() >= config_.max_queued_pongs) {
        ++server_.counters.pings_unanswered;
        return;
    }
    v1::ServerMessage m;
    auto& pong = *m.mutable_pong();
    pong.set_client_time_ns(ping.client_time_ns());
    pong.mutable_server()->set_monotonic_ns(os::monotonicNs());
    pong.mutable_server()->set_wall_ns(os::wallNs());
    pongs_.push_back(encodeServerMessage(m));
    maybeWrite();
}

bool Session::authorised(const v1::Control& control) const {
    // Each Control is checked against the token as it is now: a reload's new token
    // authorises the next Control, the old one no longer.
    if (tokenMatches(control.auth_token(), server_.tokens.get()->auth))
        return true;
    return peer_key_.unix_peer && peer_key_.own;
}

// A refusal is answered at once until the peer's free failures are spent; later ones are held
// by the back-off and take an in-flight place meanwhile, so input pauses while four are held.
// Logged once per peer and window. (Logging: call site for the rate-limited server log.)
void Session::refuseControl(const v1::Control& control) {
    ++server_.counters.control_refused;
    const auto verdict = server_.backoff.refused(peer_key_.key);
    if (verdict.log) {
        if (verdict.suppressed > 0)
            log::server().warn("client {} ({}): control refused: not authorised ({} more refused "
                               "from {} since the last report)",
                               id_, peer_, verdict.suppressed, peer_key_.key);
        else
            log::server().warn("client {} ({}): control refused: not authorised", id_, peer_);
    }
    // A token that was sent but is wrong is told apart from none: the client's token file is
    // stale, or it is another daemon's.
    const bool sent = !control.auth_token().empty();
    std::string text = peer_key_.unix_peer
                           ? "not authorised: the peer's uid is neither the daemon's nor root, and "
                           : "not authorised: ";
    if (sent)
        text += "the auth token given is wrong";
    else
        text += peer_key_.unix_peer ? "no auth token was given" : "TCP clients need the auth token";
    auto bytes = replyBytes(errorReply(control.request_id(), std::move(text)));
    if (verdict.delay.count() == 0)
        return deliver(std::move(bytes));
    ++controls_pending_;
    answerAfter(std::move(bytes), verdict.delay);
}

// A pending control's reply, sent `delay` from now (its place among the pending kept).
void Session::answerAfter(wire::SharedBytes reply, std::chrono::milliseconds delay) {
    if (delay.count() == 0)
        return controlAnswered(std::move(reply));
    auto timer = std::make_shared<asio::steady_timer>(socket_.get_executor(), delay);
    timer->async_wait([self = shared_from_this(), timer, reply](std::error_code) mutable {
        self->controlAnswered(std::move(reply));
    });
}

void Session::onControl(v1::Control control, const std::string& reply_error) {
    const auto id = control.request_id();
    if (!authorised(control))
        return refuseControl(control);
    if (!trusted_) {
        // Authorised once: this peer may now send what an authorised peer may (a big scene).
        trusted_ = true;
        reader_.setMaxMessageBytes(config_.max_control_message_bytes);
    }
    if (!reply_error.empty())
        return deliver(replyBytes(errorReply(id, reply_error)));
    ++controls_pending_;
    const std::int64_t received_ns = os::monotonicNs();
    asio::post(server_.worker, [self = shared_from_this(), control = std::move(control),
                                received_ns] {
        v1::ControlReply reply;
        try {
            reply = self->server_.hooks.control(control, received_ns);
        } catch (const std::exception& e) {
            reply = errorReply(control.request_id(), std::string("daemon error: ") + e.what());
        }
        reply.set_request_id(control.request_id());
        if (control.has_status())
            fillServerStatus(self->server_.stats(), *reply.mutable_status()->mutable_server());
        // A refusal by a rate limit is answered when a retry may succeed, its in-flight place
        // kept meanwhile: a client that sends as fast as it is answered is slowed to the rate,
        // instead of keeping this session's io thread parsing what will be refused.
        const auto hold = std::chrono::milliseconds(
            std::min<std::uint32_t>(reply.retry_after_ms(), kMaxRetryHoldMs));
        auto bytes = replyBytes(std::move(reply));
        asio::post(self->socket_.get_executor(), [self, bytes = std::move(bytes), hold]() mutable {
            self->answerAfter(std::move(bytes), hold);
        });
    });
}

void Session::controlAnswered(wire::SharedBytes reply) {
    const bool was_paused = inputPaused();
    --controls_pending_;
    if (closed_)
        return;
    deliver(std::move(reply));
    if (was_paused && !closing_) {
        processInput(); // what waited in the reader, then the socket again
        if (endedInsideAMessage())
            return;
        resumeReading();
    }
}

} // namespace handd::server
