// Boost.Beast WebSocket sessions (plain or TLS), the fan-out of the source's messages to them,
// and their pacing by TCP's acks (SendPace: what each link carries without a queue).
#include "clients/web/server.hpp"

#include <atomic>
#include <cstdio>
#include <map>
#include <memory>
#include <unordered_set>

#include <openssl/ssl.h>

#include "clients/web/core/file_limit.hpp"
#include "clients/web/core/outbox.hpp"
#include "clients/web/core/send_pace.hpp"
#include "clients/web/core/source.hpp"
#include "clients/web/http_session.hpp"
#include "os/loopback_owner.hpp"
#include "tls/server_policy.hpp"

namespace handd::web {

namespace {

constexpr std::size_t kClientMessageLimit = 64 * 1024;
// While messages are on their way (SendPace), the socket is looked at again after 1 ms,
// doubling to this (docs/web.md, "Reading handd, pacing viewers").
constexpr auto kMaxPoll = std::chrono::milliseconds(4);

class Gateway;

// A WebSocket viewer as the fan-out sees it, whatever its stream.
class Viewer {
public:
    virtual ~Viewer() = default;
    virtual void offer(Channel channel, const PayloadPtr& payload, std::int64_t now_ns) = 0;
    // Its Outbox::wantedAt of the frames and the scene, now; kept as what the gateway last
    // heard of it (WsSession::wantsChanged).
    struct Wants {
        std::int64_t frame = Outbox::kNever, scene = Outbox::kNever;
        bool operator==(const Wants&) const = default;
    };
    virtual Wants refreshWants() = 0;
    // A text message to this viewer alone (the link's status).
    virtual void notice(const std::string& json) = 0;
};

template <class Stream>
class WsSession : public Viewer, public std::enable_shared_from_this<WsSession<Stream>> {
public:
    WsSession(Gateway& gateway, Stream&& stream, Admission::Ticket ticket);
    void start(Request request);
    void offer(Channel channel, const PayloadPtr& payload, std::int64_t now_ns) override;
    void close(const char* why);
    Wants refreshWants() override { return told_ = wants(); }
    void notice(const std::string& json) override;

private:
    void closeAborted();
    Wants wants() const {
        return {outbox_.wantedAt(Channel::Frame), outbox_.wantedAt(Channel::Scene)};
    }
    // The gateway told when this viewer's wants differ from what it last heard of them (a
    // rate's next due time, an ack): a viewer that wants every frame, whose want stays "now",
    // costs it no look at the others.
    void wantsChanged();
    void read();
    void onMessage();
    void pump();
    void reply(int level, const std::string& text);

    Gateway& gateway_;
    Admission::Ticket ticket_; // its place among the viewers' slots, from its HTTP connection
    ws::stream<Stream> ws_;
    beast::flat_buffer in_;
    Outbox outbox_;
    SendPace pace_;
    Outgoing current_;
    std::uint8_t header_[kMessageDataHeader] = {};
    bool writing_ = false, waiting_ = false, closed_ = false;
    std::chrono::steady_clock::time_point drained_at_ = std::chrono::steady_clock::now();
    // The last message or control frame (ping, pong, close) the viewer sent.
    std::chrono::steady_clock::time_point heard_at_ = std::chrono::steady_clock::now();
    std::chrono::milliseconds poll_{1};
    asio::steady_timer drain_;
    // A write that has not completed within the stall timeout: a peer whose receive window
    // stayed shut while the pace still had room (pump() sees no stall while writing).
    asio::steady_timer write_stall_;
    std::uint64_t writes_ = 0;
    Wants told_; // what the gateway's last rewant() heard
};

class Gateway : public SourceSink, public HttpHost {
public:
    explicit Gateway(const ServerOptions& options)
        : options_(options)
        , access_(options.viewer_token, options.require_viewer_token)
        , acceptor_(io_)
        , accept_pause_(io_)
        , signals_(io_, SIGINT, SIGTERM) {}

    int run();

    // Source threads.
    void onWelcome(PayloadPtr p) override {
        asio::post(io_, [this, p] { welcome_ = p, publish(Channel::Welcome, p); });
    }
    void onFrame(PayloadPtr frame, PayloadPtr scene) override {
        asio::post(io_, [this, frame, scene] {
            if (frame)
                publish(Channel::Frame, frame);
            if (scene)
                publish(Channel::Scene, scene);
            rewant();
        });
    }
    void onEvent(PayloadPtr p) override {
        asio::post(io_, [this, p] { publish(Channel::Event, p); });
    }
    void onStatus(PayloadPtr p) override {
        asio::post(io_, [this, p] {
            // One the status thread read before the link went down (or before the frames'
            // link is up) would latch a daemon that is not there.
            if (handd_up_)
                status_ = p, publish(Channel::Status, p);
        });
    }
    void onLink(bool connected, const std::string& what) override {
        std::fprintf(stderr, "handd-web: handd %s: %s\n", connected ? "up" : "down", what.c_str());
        asio::post(io_, [this, connected, what] { link(connected, what); });
    }
    bool wants(Channel channel, std::int64_t now_ns) const override {
        const auto& at = channel == Channel::Scene ? scene_wanted_at_ : frame_wanted_at_;
        return now_ns >= at.load(std::memory_order_relaxed);
    }

    // io thread.
    const ServerOptions& options() const override { return options_; }
    Counters& counters() override { return counters_; }
    ViewerAccess& access() override { return access_; }
    void upgrade(beast::tcp_stream&& stream, Request request, Admission::Ticket ticket) override {
        std::make_shared<WsSession<beast::tcp_stream>>(*this, std::move(stream), std::move(ticket))
            ->start(std::move(request));
    }
    void upgrade(TlsStream&& stream, Request request, Admission::Ticket ticket) override {
        std::make_shared<WsSession<TlsStream>>(*this, std::move(stream), std::move(ticket))
            ->start(std::move(request));
    }
    PayloadPtr latched(Channel c) const {
        return c == Channel::Welcome ? welcome_ : c == Channel::Status ? status_ : nullptr;
    }
    void add(const std::shared_ptr<Viewer>& s) { sessions_.insert(s); }
    void remove(const std::shared_ptr<Viewer>& s) { sessions_.erase(s), rewant(); }
    // After anything that changes what a viewer would take (its subscriptions, an offer, a
    // message taken to write, an ack): when the source is next to build frames and scenes.
    void rewant() {
        std::int64_t frame = Outbox::kNever, scene = Outbox::kNever;
        for (const auto& s : sessions_) {
            const Viewer::Wants w = s->refreshWants();
            frame = std::min(frame, w.frame);
            scene = std::min(scene, w.scene);
        }
        frame_wanted_at_.store(frame, std::memory_order_relaxed);
        scene_wanted_at_.store(scene, std::memory_order_relaxed);
    }
    const std::string& sessionId() const { return session_id_; }
    // The warning status a viewer gets at connect while handd is down ("" while it is up).
    const std::string& linkNotice() const { return link_notice_; }

private:
    void accept();
    void admit(tcp::socket socket);
    // Who the connection is for the per-peer bounds: its address; on loopback the uid that
    // owns the peer's socket (every local user may use any 127/8 address), "loopback" when
    // the kernel does not say.
    static std::string admissionPeer(tcp::socket& socket, const asio::ip::address& peer,
                                     bool loopback);
    // handd's link lost: nothing it last said is latched (a new viewer would take a dead
    // daemon's Status and Welcome for a live one), and every viewer is told, as a Foxglove
    // warning status, until it is back.
    void link(bool connected, const std::string& what) {
        if (connected) {
            handd_up_ = true;
            if (link_notice_.empty())
                return;
            link_notice_.clear();
            notifyAll(removeStatusJson(kLinkStatusId));
            // Without the id: a note, not a status that stays shown.
            notifyAll(statusJson(0, "handd is up again: " + what));
            return;
        }
        handd_up_ = false;
        status_.reset();
        welcome_.reset();
        link_notice_ = statusJson(1, "handd is down: " + what + " (retrying)", kLinkStatusId);
        notifyAll(link_notice_);
    }
    void notifyAll(const std::string& json) {
        const std::vector<std::shared_ptr<Viewer>> all(sessions_.begin(), sessions_.end());
        for (const auto& s : all)
            s->notice(json);
    }
    void publish(Channel channel, const PayloadPtr& payload) {
        const auto now = std::chrono::steady_clock::now().time_since_epoch().count();
        // A copy: a session that fails closes and removes itself meanwhile.
        const std::vector<std::shared_ptr<Viewer>> all(sessions_.begin(), sessions_.end());
        for (const auto& s : all)
            s->offer(channel, payload, now);
    }

    ServerOptions options_;
    ViewerAccess access_;
    std::optional<asio::ssl::context> tls_;
    // Before io_: its handlers' sessions give their tickets back as they go.
    std::optional<Admission> admission_;
    asio::io_context io_{1};
    tcp::acceptor acceptor_;
    asio::steady_timer accept_pause_; // accept's back-off while descriptors are out
    AcceptBackoff backoff_;
    asio::signal_set signals_;
    std::unordered_set<std::shared_ptr<Viewer>> sessions_;
    std::atomic<std::int64_t> frame_wanted_at_{Outbox::kNever};
    std::atomic<std::int64_t> scene_wanted_at_{Outbox::kNever};
    PayloadPtr welcome_, status_;
    bool handd_up_ = false;   // the frames' link to handd (Source's onLink)
    std::string link_notice_; // statusJson of the link's warning while handd is down
    Counters counters_;
    std::string session_id_ =
        std::to_string(std::chrono::system_clock::now().time_since_epoch().count());
};

template <class Stream>
WsSession<Stream>::WsSession(Gateway& gateway, Stream&& stream, Admission::Ticket ticket)
    : gateway_(gateway)
    , ticket_(std::move(ticket))
    , ws_(std::move(stream))
    , drain_(ws_.get_executor())
    , write_stall_(ws_.get_executor()) {}

template <class Stream> void WsSession<Stream>::start(Request request) {
    ws::stream_base::timeout timeout{};
    timeout.handshake_timeout = std::chrono::seconds(10);
    timeout.idle_timeout = gateway_.options().stall_timeout;
    timeout.keep_alive_pings = true;
    ws_.set_option(timeout);
    ws_.set_option(ws::stream_base::decorator([](ws::response_type& res) {
        res.set(http::field::sec_websocket_protocol, kSubprotocol);
        res.set(http::field::server, "handd-web");
    }));
    ws_.read_message_max(kClientMessageLimit);
    // Beast's idle timeout counts control frames as heard too (a viewer that only answers the
    // keep-alive pings is alive): so does heard_at_.
    ws_.control_callback([this](ws::frame_type, beast::string_view) {
        heard_at_ = std::chrono::steady_clock::now();
    });
    gateway_.add(this->shared_from_this());
    ws_.async_accept(request, [self = this->shared_from_this()](beast::error_code ec) {
        if (ec) {
            self->gateway_.counters().count("WebSocket handshake failed", ec.message());
            return self->close(nullptr);
        }
        self->outbox_.queueText(serverInfoJson(self->gateway_.sessionId()));
        self->outbox_.queueText(advertiseJson());
        if (!self->gateway_.linkNotice().empty())
            self->outbox_.queueText(self->gateway_.linkNotice());
        self->pump();
        self->read();
    });
}

template <class Stream> void WsSession<Stream>::close(const char* why) {
    if (closed_)
        return;
    closed_ = true;
    if (why != nullptr)
        gateway_.counters().count(std::string("WebSocket dropped: ") + why);
    beast::error_code ignored;
    beast::get_lowest_layer(ws_).socket().shutdown(tcp::socket::shutdown_both, ignored);
    beast::get_lowest_layer(ws_).socket().close(ignored);
    drain_.cancel();
    write_stall_.cancel();
    gateway_.remove(this->shared_from_this());
}

// An operation of ours ended with operation_aborted though this session closed nothing: Beast
// closed the socket under it. Its idle timeout does so after a silence of over half the stall
// timeout (a ping at half, the end at the next tick of its timer), and tells only the first
// operation to look, which may be its own keep-alive ping, blocked on the full socket, rather
// than our read or write. So a silence that long is the stall; anything else (the ping's own
// write failing on a vanished peer) closes without a reason, as before.
template <class Stream> void WsSession<Stream>::closeAborted() {
    const auto silent = std::chrono::steady_clock::now() - heard_at_;
    const auto half =
        std::chrono::duration_cast<std::chrono::milliseconds>(gateway_.options().stall_timeout) / 2;
    close(silent > half ? "stalled (no pong within the stall timeout)" : nullptr);
}

template <class Stream> void WsSession<Stream>::read() {
    ws_.async_read(in_, [self = this->shared_from_this()](beast::error_code ec, std::size_t) {
        if (ec) {
            if (ec == ws::error::message_too_big)
                self->gateway_.counters().count("WebSocket message too large");
            else if (ec == beast::error::timeout && !self->closed_)
                return self->close("stalled (no pong within the stall timeout)");
            else if (ec == asio::error::operation_aborted && !self->closed_)
                return self->closeAborted();
            else if (ec != ws::error::closed && ec != asio::error::eof && !self->closed_)
                self->gateway_.counters().count("WebSocket read failed", ec.message());
            return self->close(nullptr);
        }
        self->heard_at_ = std::chrono::steady_clock::now();
        self->onMessage();
        if (!self->closed_)
            self->read();
    });
}

template <class Stream> void WsSession<Stream>::reply(int level, const std::string& text) {
    if (!outbox_.queueText(statusJson(level, text)))
        close("slow consumer (status replies)");
}

template <class Stream> void WsSession<Stream>::notice(const std::string& json) {
    // Before its handshake is done (the stream opens with it) a write would run beside the
    // handshake's (Beast asserts it); and serverInfo must come first. The handshake's end
    // queues the notice in force.
    if (closed_ || !ws_.is_open())
        return;
    if (!outbox_.queueText(json))
        return close("slow consumer (status replies)");
    pump();
}

template <class Stream> void WsSession<Stream>::onMessage() {
    const std::string text = beast::buffers_to_string(in_.data());
    in_.consume(in_.size());
    if (!ws_.got_text()) {
        gateway_.counters().count("WebSocket binary message refused");
        reply(2, "handd-web takes no binary messages (no clientPublish)");
        return pump();
    }
    const ClientOp op = parseClientOp(text);
    switch (op.kind) {
    case ClientOp::Kind::Subscribe:
        for (const auto& item : op.subscribe) {
            const std::string error = outbox_.subscribe(item);
            if (!error.empty()) {
                gateway_.counters().count("subscribe refused", error);
                reply(2, "subscribe: " + error);
                continue;
            }
            if (const auto c = channelFromId(item.channel_id))
                if (const PayloadPtr p = gateway_.latched(*c))
                    outbox_.offerTo(item.id, p);
        }
        gateway_.rewant();
        break;
    case ClientOp::Kind::Unsubscribe:
        for (const auto id : op.unsubscribe)
            if (!outbox_.unsubscribe(id))
                reply(1, "unsubscribe: no subscription " + std::to_string(id));
        gateway_.rewant();
        break;
    case ClientOp::Kind::Ack:
        if (!outbox_.ack(op.unsubscribe.front()))
            reply(1, "ack: no subscription " + std::to_string(op.unsubscribe.front()));
        wantsChanged();
        break;
    case ClientOp::Kind::Unsupported:
    case ClientOp::Kind::Invalid:
        gateway_.counters().count("client message refused", op.loggable);
        reply(2, op.error);
        break;
    }
    pump();
}

template <class Stream>
void WsSession<Stream>::offer(Channel channel, const PayloadPtr& payload, std::int64_t now_ns) {
    if (closed_)
        return;
    if (!outbox_.offer(channel, payload, now_ns))
        return close("slow consumer (event queue over its budget)");
    pump();
}

template <class Stream> void WsSession<Stream>::wantsChanged() {
    // Against what the gateway last heard, however it heard it (an offer, a subscription):
    // a want that changed back to what this viewer itself last told would go unheard.
    if (wants() != told_)
        gateway_.rewant();
}

template <class Stream> void WsSession<Stream>::pump() {
    if (closed_ || writing_ || waiting_ || outbox_.empty())
        return;
    // Pace by the link (SendPace; the acks' times are the kernel's, however late this looks).
    const auto now = std::chrono::steady_clock::now();
    const std::int64_t now_ns = now.time_since_epoch().count();
    const int fd = beast::get_lowest_layer(ws_).socket().native_handle();
    const bool room = roomOn(pace_, fd, now_ns);
    if (!room) {
        if (now - drained_at_ > gateway_.options().stall_timeout)
            return close("stalled (its kernel queue did not drain)");
        waiting_ = true;
        drain_.expires_after(poll_);
        poll_ = std::min(poll_ * 2, std::chrono::milliseconds(kMaxPoll));
        drain_.async_wait([self = this->shared_from_this()](beast::error_code ec) {
            self->waiting_ = false;
            if (!ec)
                self->pump();
        });
        return;
    }
    drained_at_ = now;
    poll_ = std::chrono::milliseconds(1);
    auto next = outbox_.next();
    if (!next)
        return;
    if (!next->text)
        wantsChanged(); // a newest-wins slot emptied: its next message may be due later
    current_ = std::move(*next);
    writing_ = true;
    write_stall_.expires_after(gateway_.options().stall_timeout);
    write_stall_.async_wait(
        [self = this->shared_from_this(), write = ++writes_](beast::error_code ec) {
            if (!ec && self->writing_ && self->writes_ == write)
                self->close("stalled (a write waited longer than the stall timeout)");
        });
    auto done = [self = this->shared_from_this(), fd, now_ns](beast::error_code ec, std::size_t) {
        self->writing_ = false;
        self->current_ = {};
        self->write_stall_.cancel();
        if (ec) {
            // Beast's idle timeout ends the pending write and read alike; whichever handler
            // runs first says why the viewer went, so a stall reads the same in the log.
            if (ec == beast::error::timeout && !self->closed_)
                return self->close("stalled (no pong within the stall timeout)");
            if (ec == asio::error::operation_aborted && !self->closed_)
                return self->closeAborted();
            if (ec != ws::error::closed && !self->closed_)
                self->gateway_.counters().count("WebSocket write failed", ec.message());
            return self->close(nullptr);
        }
        wroteOn(self->pace_, fd, now_ns);
        self->pump();
    };
    if (current_.text) {
        ws_.text(true);
        ws_.async_write(asio::buffer(current_.json), std::move(done));
        return;
    }
    messageDataHeader(header_, current_.subscription, current_.payload->timestamp_ns);
    ws_.binary(true);
    const std::array<asio::const_buffer, 2> buffers{asio::buffer(header_),
                                                    asio::buffer(current_.payload->bytes)};
    ws_.async_write(buffers, std::move(done));
}

void Gateway::accept() {
    acceptor_.async_accept([this](beast::error_code ec, tcp::socket socket) {
        if (ec == asio::error::operation_aborted)
            return;
        if (!ec) {
            if (const std::string line = backoff_.succeeded(std::chrono::steady_clock::now());
                !line.empty())
                std::fprintf(stderr, "handd-web: %s\n", line.c_str());
            admit(std::move(socket));
        } else if (ec.category() == asio::error::get_system_category() &&
                   AcceptBackoff::exhausted(ec.value())) {
            // The connection stays in the backlog: an accept now would fail at once again.
            std::string line;
            const auto pause =
                backoff_.failed(ec.message(), admission_->connections() + admission_->handshakes(),
                                options_.max_connections, line);
            if (!line.empty())
                std::fprintf(stderr, "handd-web: %s\n", line.c_str());
            accept_pause_.expires_after(pause);
            accept_pause_.async_wait([this](beast::error_code e) {
                if (!e)
                    accept();
            });
            return;
        } else {
            counters_.count("accept failed", ec.message());
        }
        accept();
    });
}

std::string Gateway::admissionPeer(tcp::socket& socket, const asio::ip::address& peer,
                                   bool loopback) {
    if (!loopback)
        return peer.to_string();
    const std::optional<uid_t> uid = os::loopbackPeerUid(socket.native_handle());
    return uid ? "loopback uid " + std::to_string(*uid) : std::string("loopback");
}

// A refusal closes at once: the peer's next try is its own, and no slot waits on it.
void Gateway::admit(tcp::socket socket) {
    beast::error_code ec;
    const bool handshake = tls_.has_value();
    Admission::Ticket ticket;
    Admission::Refusal refused = admission_->roomFor(handshake);
    std::string peer_name;
    auto peer = socket.remote_endpoint(ec).address();
    if (refused == Admission::Refusal::kNone) {
        if (peer.is_v6() && peer.to_v6().is_v4_mapped())
            peer = asio::ip::make_address_v4(asio::ip::v4_mapped, peer.to_v6());
        peer_name = admissionPeer(socket, peer, !ec && peer.is_loopback());
        if (ec)
            peer_name = "?"; // gone already: one peer for all such
        refused = admission_->admit(peer_name, handshake, ticket);
    }
    if (refused != Admission::Refusal::kNone) {
        const auto& limits = admission_->limits();
        std::string detail;
        if (refused == Admission::Refusal::kPeer)
            detail = peer_name + " (" + std::to_string(limits.per_peer) + " per peer)";
        else if (refused == Admission::Refusal::kPeerHandshakes)
            detail = peer_name + " (" + std::to_string(limits.handshakes_per_peer) + " per peer)";
        counters_.count(Admission::reason(refused), detail);
        beast::error_code ignored;
        socket.close(ignored);
        return;
    }
    socket.set_option(tcp::no_delay(true), ec);
    const bool loopback = peer.is_loopback();
    std::string key;
    if (peer.is_v4()) {
        const auto bytes = peer.to_v4().to_bytes();
        key = ViewerAccess::peerKey(bytes.data(), bytes.size());
    } else {
        const auto bytes = peer.to_v6().to_bytes();
        key = ViewerAccess::peerKey(bytes.data(), bytes.size());
    }
    if (tls_)
        std::make_shared<HttpSession<TlsStream>>(
            *this, TlsStream(beast::tcp_stream(std::move(socket)), *tls_), std::move(ticket),
            loopback, std::move(key))
            ->start();
    else
        std::make_shared<HttpSession<beast::tcp_stream>>(
            *this, beast::tcp_stream(std::move(socket)), std::move(ticket), loopback,
            std::move(key))
            ->start();
}

int Gateway::run() {
    if (!options_.tls_cert_file.empty()) {
        tls_.emplace(asio::ssl::context::tls_server);
        try {
            tls::configureServer(
                tls_->native_handle(),
                {options_.tls_cert_file, options_.tls_key_file, "", "--tls-cert", "--tls-key", ""});
        } catch (const std::exception& e) {
            std::fprintf(stderr, "handd-web: %s\n", e.what());
            return 2;
        }
    }
    // A connection past the descriptors would fail at accept, not be closed there as
    // --max-connections says: the soft limit is raised to fit, or the cap lowered to it.
    // TLS handshakes in progress hold descriptors beside the viewers' slots.
    const std::size_t handshakes = tls_ ? options_.max_handshakes : 0;
    const FileLimit files = fitFileLimit(options_.max_connections + handshakes);
    if (!files.warning.empty())
        std::fprintf(stderr, "handd-web: warning: %s\n", files.warning.c_str());
    if (files.max_connections < options_.max_connections + handshakes) {
        // Lowered: the handshakes' share goes down with the slots'.
        const std::size_t fit = files.max_connections;
        options_.max_handshakes =
            std::max<std::size_t>(1, handshakes * fit / (options_.max_connections + handshakes));
        options_.max_connections =
            std::max<std::size_t>(1, fit - (tls_ ? options_.max_handshakes : 0));
    }
    AdmissionLimits limits;
    limits.connections = options_.max_connections;
    limits.handshakes = options_.max_handshakes;
    limits.per_peer = options_.max_connections_per_peer;
    limits.handshakes_per_peer = std::min(options_.max_connections_per_peer, kHandshakesPerPeer);
    admission_.emplace(limits);
    beast::error_code ec;
    const auto address = asio::ip::make_address(options_.listen_address, ec);
    if (ec) {
        std::fprintf(stderr, "handd-web: --listen: bad address %s\n",
                     options_.listen_address.c_str());
        return 2;
    }
    if (!address.is_loopback() && options_.viewer_token.empty() && !options_.allow_anonymous) {
        std::fprintf(stderr,
                     "handd-web: listening on %s, beyond loopback, needs --viewer-token-file "
                     "(or --allow-anonymous: anyone who reaches it can watch the hand)\n",
                     options_.listen_address.c_str());
        return 2;
    }
    const tcp::endpoint endpoint(address, options_.listen_port);
    acceptor_.open(endpoint.protocol(), ec);
    if (!ec)
        acceptor_.set_option(asio::socket_base::reuse_address(true), ec);
    if (!ec)
        acceptor_.bind(endpoint, ec);
    if (!ec)
        acceptor_.listen(asio::socket_base::max_listen_connections, ec);
    if (ec) {
        std::fprintf(stderr, "handd-web: cannot listen on %s:%u: %s\n",
                     options_.listen_address.c_str(), options_.listen_port, ec.message().c_str());
        return 1;
    }
    const auto bound = acceptor_.local_endpoint();
    const std::string host = bound.address().is_v6() ? "[" + bound.address().to_string() + "]"
                                                     : bound.address().to_string();
    const bool beyond = !bound.address().is_loopback();
    if (beyond && !tls_)
        std::fprintf(stderr,
                     "handd-web: warning: listening beyond loopback without TLS: anyone on the "
                     "path to %s can read the frames%s\n",
                     host.c_str(), options_.viewer_token.empty() ? "" : " and the viewer token");
    if (beyond && options_.viewer_token.empty())
        std::fprintf(stderr,
                     "handd-web: warning: no viewer token (--allow-anonymous): anyone who "
                     "reaches %s can watch the hand\n",
                     host.c_str());
    const char* s = tls_ ? "s" : "";
    std::printf("handd-web: page http%s://%s:%u/ (Foxglove WebSocket ws%s://%s:%u)\n", s,
                host.c_str(), bound.port(), s, host.c_str(), bound.port());
    std::fflush(stdout);
    accept();
    signals_.async_wait([this](beast::error_code, int) {
        accept_pause_.cancel();
        acceptor_.close();
        io_.stop();
    });
    Source source(options_.connect, options_.status_token, *this,
                  {options_.read_token, options_.tls_ca_file});
    io_.run();
    return 0;
}

} // namespace

int runServer(const ServerOptions& options) {
    Gateway gateway(options);
    return gateway.run();
}

} // namespace handd::web
