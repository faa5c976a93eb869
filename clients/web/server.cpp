// Boost.Beast HTTP and WebSocket sessions, the fan-out of the source's messages to them, and
// their pacing by what each socket's kernel queue has not yet delivered.
#include "clients/web/server.hpp"

#include <atomic>
#include <cstdio>
#include <map>
#include <memory>
#include <unordered_set>
#include <utility> // before Asio 1.74's awaitable.hpp, which uses std::exchange without it

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>

#include "clients/web/core/channels.hpp"
#include "clients/web/core/counters.hpp"
#include "clients/web/core/outbox.hpp"
#include "clients/web/core/send_pace.hpp"
#include "clients/web/core/source.hpp"

namespace handd::web {

namespace {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace ws = beast::websocket;
using tcp = asio::ip::tcp;

constexpr std::size_t kHeaderLimit = 8 * 1024;
constexpr std::size_t kBodyLimit = 4 * 1024;
constexpr std::size_t kClientMessageLimit = 64 * 1024;
constexpr auto kHttpTimeout = std::chrono::seconds(10);
// While messages are on their way (SendPace), the socket is looked at again after 1 ms,
// doubling to this (docs/web.md, "Reading handd, pacing viewers").
constexpr auto kMaxPoll = std::chrono::milliseconds(4);

class Gateway;

// An open connection, counted against max_connections until it is destroyed.
struct Slot {
    explicit Slot(Gateway& g);
    ~Slot();
    Gateway& gateway;
};

class WsSession : public std::enable_shared_from_this<WsSession> {
public:
    WsSession(Gateway& gateway, tcp::socket socket);
    void start(http::request<http::string_body> request);
    void offer(Channel channel, const PayloadPtr& payload, std::int64_t now_ns);
    void close(const char* why);
    bool wants(Channel channel) const { return outbox_.subscribed(channel); }

private:
    void read();
    void onMessage();
    void pump();
    void reply(int level, const std::string& text);

    Gateway& gateway_;
    Slot slot_;
    ws::stream<beast::tcp_stream> ws_;
    beast::flat_buffer in_;
    Outbox outbox_;
    SendPace pace_;
    Outgoing current_;
    std::uint8_t header_[kMessageDataHeader] = {};
    bool writing_ = false, waiting_ = false, closed_ = false;
    std::chrono::steady_clock::time_point drained_at_ = std::chrono::steady_clock::now();
    std::chrono::milliseconds poll_{1};
    asio::steady_timer drain_;
};

class Gateway : public SourceSink {
public:
    explicit Gateway(const ServerOptions& options)
        : options_(options)
        , acceptor_(io_)
        , signals_(io_, SIGINT, SIGTERM) {}

    int run();

    // Source threads.
    void onWelcome(PayloadPtr p) override {
        asio::post(io_, [this, p] { welcome_ = p, publish(Channel::Welcome, p); });
    }
    void onFrame(PayloadPtr frame, PayloadPtr scene) override {
        asio::post(io_, [this, frame, scene] {
            publish(Channel::Frame, frame);
            if (scene)
                publish(Channel::Scene, scene);
        });
    }
    void onEvent(PayloadPtr p) override {
        asio::post(io_, [this, p] { publish(Channel::Event, p); });
    }
    void onStatus(PayloadPtr p) override {
        asio::post(io_, [this, p] { status_ = p, publish(Channel::Status, p); });
    }
    void onLink(bool connected, const std::string& what) override {
        std::fprintf(stderr, "handd-web: handd %s: %s\n", connected ? "up" : "down", what.c_str());
    }
    bool wantsScene() const override { return scene_subscribers_.load() > 0; }

    // io thread.
    const ServerOptions& options() const { return options_; }
    Counters& counters() { return counters_; }
    PayloadPtr latched(Channel c) const {
        return c == Channel::Welcome ? welcome_ : c == Channel::Status ? status_ : nullptr;
    }
    void add(const std::shared_ptr<WsSession>& s) { sessions_.insert(s); }
    void remove(const std::shared_ptr<WsSession>& s) { sessions_.erase(s), recount(); }
    void recount() {
        int n = 0;
        for (const auto& s : sessions_)
            n += s->wants(Channel::Scene) ? 1 : 0;
        scene_subscribers_ = n;
    }
    void opened() { ++open_; }
    void closed() { --open_; }
    const std::string& sessionId() const { return session_id_; }

private:
    void accept();
    void publish(Channel channel, const PayloadPtr& payload) {
        const auto now = std::chrono::steady_clock::now().time_since_epoch().count();
        // A copy: a session that fails closes and removes itself meanwhile.
        const std::vector<std::shared_ptr<WsSession>> all(sessions_.begin(), sessions_.end());
        for (const auto& s : all)
            s->offer(channel, payload, now);
    }

    ServerOptions options_;
    std::size_t open_ = 0; // before io_: its handlers' sessions count down as they go
    asio::io_context io_{1};
    tcp::acceptor acceptor_;
    asio::signal_set signals_;
    std::unordered_set<std::shared_ptr<WsSession>> sessions_;
    std::atomic<int> scene_subscribers_{0};
    PayloadPtr welcome_, status_;
    Counters counters_;
    std::string session_id_ =
        std::to_string(std::chrono::system_clock::now().time_since_epoch().count());
};

class HttpSession : public std::enable_shared_from_this<HttpSession> {
public:
    HttpSession(Gateway& gateway, tcp::socket socket)
        : gateway_(gateway)
        , slot_(gateway)
        , stream_(std::move(socket)) {}
    void start() { read(); }

private:
    void read() {
        parser_.emplace();
        parser_->header_limit(kHeaderLimit);
        parser_->body_limit(kBodyLimit);
        stream_.expires_after(kHttpTimeout);
        http::async_read(stream_, buffer_, *parser_,
                         [self = shared_from_this()](beast::error_code ec, std::size_t) {
                             self->onRequest(ec);
                         });
    }

    void onRequest(beast::error_code ec) {
        if (ec == http::error::end_of_stream || ec == beast::error::timeout ||
            ec == asio::error::operation_aborted)
            return;
        if (ec == http::error::header_limit || ec == http::error::buffer_overflow)
            return refuse(http::status::request_header_fields_too_large, "header too large", ec);
        if (ec == http::error::body_limit)
            return refuse(http::status::payload_too_large, "body too large", ec);
        if (ec)
            return refuse(http::status::bad_request, "malformed request", ec);
        auto request = parser_->release();
        if (ws::is_upgrade(request))
            return upgrade(std::move(request));
        if (request.method() != http::verb::get && request.method() != http::verb::head)
            return respond(request, http::status::method_not_allowed, "GET only\n", "text/plain");
        const std::string_view target(request.target().data(), request.target().size());
        const StaticFile file = serveStatic(gateway_.options().roots, target);
        if (file.status != 200)
            gateway_.counters().count("HTTP " + std::to_string(file.status),
                                      std::string(target.substr(0, 120)));
        respond(request, static_cast<http::status>(file.status), file.body, file.content_type);
    }

    void upgrade(http::request<http::string_body> request) {
        const auto protocols = request[http::field::sec_websocket_protocol];
        bool ok = request.target() == "/";
        bool found = false;
        http::token_list list(protocols);
        for (const auto& p : list)
            found = found || p == kSubprotocol;
        if (!ok || !found) {
            gateway_.counters().count("WebSocket refused",
                                      "needs / and " + std::string(kSubprotocol));
            return respond(request, http::status::bad_request,
                           std::string("WebSocket: path / and subprotocol ") + kSubprotocol + "\n",
                           "text/plain");
        }
        stream_.expires_never();
        std::make_shared<WsSession>(gateway_, stream_.release_socket())->start(std::move(request));
    }

    void refuse(http::status status, const char* what, beast::error_code ec) {
        gateway_.counters().count(std::string("HTTP refused: ") + what, ec.message());
        http::request<http::string_body> none;
        none.keep_alive(false);
        respond(none, status, std::string(what) + "\n", "text/plain");
    }

    void respond(const http::request<http::string_body>& request, http::status status,
                 std::string body, const char* type) {
        auto res = std::make_shared<http::response<http::string_body>>(status, 11);
        res->set(http::field::server, "handd-web");
        res->set(http::field::content_type, type);
        res->set(http::field::cache_control, "no-cache");
        res->set("X-Content-Type-Options", "nosniff");
        const bool keep = request.keep_alive() && static_cast<int>(status) < 400;
        res->keep_alive(keep);
        const bool head = request.method() == http::verb::head;
        res->body() = std::move(body);
        res->prepare_payload();
        if (head)
            res->body().clear();
        stream_.expires_after(kHttpTimeout);
        auto write = [self = shared_from_this(), res, keep](beast::error_code e, std::size_t) {
            if (!e && keep)
                return self->read();
            beast::error_code ignored;
            self->stream_.socket().shutdown(tcp::socket::shutdown_send, ignored);
        };
        http::async_write(stream_, *res, std::move(write));
    }

    Gateway& gateway_;
    Slot slot_;
    beast::tcp_stream stream_;
    beast::flat_buffer buffer_{kHeaderLimit + kBodyLimit};
    std::optional<http::request_parser<http::string_body>> parser_;
};

Slot::Slot(Gateway& g)
    : gateway(g) {
    gateway.opened();
}
Slot::~Slot() {
    gateway.closed();
}

WsSession::WsSession(Gateway& gateway, tcp::socket socket)
    : gateway_(gateway)
    , slot_(gateway)
    , ws_(std::move(socket))
    , drain_(ws_.get_executor()) {}

void WsSession::start(http::request<http::string_body> request) {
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
    gateway_.add(shared_from_this());
    ws_.async_accept(request, [self = shared_from_this()](beast::error_code ec) {
        if (ec) {
            self->gateway_.counters().count("WebSocket handshake failed", ec.message());
            return self->close(nullptr);
        }
        self->outbox_.queueText(serverInfoJson(self->gateway_.sessionId()));
        self->outbox_.queueText(advertiseJson());
        self->pump();
        self->read();
    });
}

void WsSession::close(const char* why) {
    if (closed_)
        return;
    closed_ = true;
    if (why != nullptr)
        gateway_.counters().count(std::string("WebSocket dropped: ") + why);
    beast::error_code ignored;
    beast::get_lowest_layer(ws_).socket().shutdown(tcp::socket::shutdown_both, ignored);
    beast::get_lowest_layer(ws_).socket().close(ignored);
    drain_.cancel();
    gateway_.remove(shared_from_this());
}

void WsSession::read() {
    ws_.async_read(in_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
        if (ec) {
            if (ec == ws::error::message_too_big)
                self->gateway_.counters().count("WebSocket message too large");
            else if (ec == beast::error::timeout)
                self->gateway_.counters().count(
                    "WebSocket dropped: stalled (no pong within the stall timeout)");
            else if (ec != ws::error::closed && ec != asio::error::eof &&
                     ec != asio::error::operation_aborted && !self->closed_)
                self->gateway_.counters().count("WebSocket read failed", ec.message());
            return self->close(nullptr);
        }
        self->onMessage();
        if (!self->closed_)
            self->read();
    });
}

void WsSession::reply(int level, const std::string& text) {
    if (!outbox_.queueText(statusJson(level, text)))
        close("slow consumer (status replies)");
}

void WsSession::onMessage() {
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
        gateway_.recount();
        break;
    case ClientOp::Kind::Unsubscribe:
        for (const auto id : op.unsubscribe)
            if (!outbox_.unsubscribe(id))
                reply(1, "unsubscribe: no subscription " + std::to_string(id));
        gateway_.recount();
        break;
    case ClientOp::Kind::Ack:
        if (!outbox_.ack(op.unsubscribe.front()))
            reply(1, "ack: no subscription " + std::to_string(op.unsubscribe.front()));
        break;
    case ClientOp::Kind::Unsupported:
    case ClientOp::Kind::Invalid:
        gateway_.counters().count("client message refused", op.error);
        reply(2, op.error);
        break;
    }
    pump();
}

void WsSession::offer(Channel channel, const PayloadPtr& payload, std::int64_t now_ns) {
    if (closed_)
        return;
    if (!outbox_.offer(channel, payload, now_ns))
        return close("slow consumer (event queue over its budget)");
    pump();
}

void WsSession::pump() {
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
        drain_.async_wait([self = shared_from_this()](beast::error_code ec) {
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
    current_ = std::move(*next);
    writing_ = true;
    auto done = [self = shared_from_this(), fd, now_ns](beast::error_code ec, std::size_t) {
        self->writing_ = false;
        self->current_ = {};
        if (ec)
            return self->close(nullptr);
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
            if (open_ >= options_.max_connections) {
                counters_.count("connection refused: at max_connections");
                beast::error_code ignored;
                socket.close(ignored);
            } else {
                socket.set_option(tcp::no_delay(true), ec);
                std::make_shared<HttpSession>(*this, std::move(socket))->start();
            }
        } else {
            counters_.count("accept failed", ec.message());
        }
        accept();
    });
}

int Gateway::run() {
    beast::error_code ec;
    const auto address = asio::ip::make_address(options_.listen_address, ec);
    if (ec) {
        std::fprintf(stderr, "handd-web: --listen: bad address %s\n",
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
    if (!bound.address().is_loopback())
        std::fprintf(stderr,
                     "handd-web: warning: listening beyond loopback without TLS: anyone "
                     "who reaches %s can watch the hand\n",
                     host.c_str());
    std::printf("handd-web: page http://%s:%u/ (Foxglove WebSocket ws://%s:%u)\n", host.c_str(),
                bound.port(), host.c_str(), bound.port());
    std::fflush(stdout);
    accept();
    signals_.async_wait([this](beast::error_code, int) {
        acceptor_.close();
        io_.stop();
    });
    Source source(options_.connect, options_.status_token, *this);
    io_.run();
    return 0;
}

} // namespace

int runServer(const ServerOptions& options) {
    Gateway gateway(options);
    return gateway.run();
}

} // namespace handd::web
