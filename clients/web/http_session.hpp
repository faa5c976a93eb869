// handd-web's HTTP connections, plain or TLS: the TLS handshake (plain HTTP on a TLS port
// refused), the page's files, the viewer token's sign-in, the hand-over of a WebSocket upgrade.
// Included by server.cpp alone, Beast's one translation unit.
#pragma once

#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <type_traits>
#include <utility> // before Asio 1.74's awaitable.hpp, which uses std::exchange without it
#include <vector>

#include <boost/asio.hpp>
#include <boost/asio/ssl.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/ssl.hpp>
#include <boost/beast/websocket.hpp>
#include <boost/beast/websocket/ssl.hpp>

#include "clients/web/core/admission.hpp"
#include "clients/web/core/channels.hpp"
#include "clients/web/core/counters.hpp"
#include "clients/web/core/static_files.hpp"
#include "clients/web/core/viewer_access.hpp"
#include "clients/web/server.hpp"

namespace handd::web {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace ws = beast::websocket;
using tcp = asio::ip::tcp;
using Request = http::request<http::string_body>;
using TlsStream = beast::ssl_stream<beast::tcp_stream>;

constexpr std::size_t kHeaderLimit = 8 * 1024;
constexpr std::size_t kBodyLimit = 4 * 1024;
constexpr auto kHttpTimeout = std::chrono::seconds(10);

// What an HTTP connection needs of the gateway (its io thread's).
class HttpHost {
public:
    virtual const ServerOptions& options() const = 0;
    virtual Counters& counters() = 0;
    virtual ViewerAccess& access() = 0;
    // The connection's place (its Admission::Ticket) goes with it to the WebSocket.
    virtual void upgrade(beast::tcp_stream&& stream, Request request, Admission::Ticket ticket) = 0;
    virtual void upgrade(TlsStream&& stream, Request request, Admission::Ticket ticket) = 0;

protected:
    ~HttpHost() = default;
};

template <class Stream>
class HttpSession : public std::enable_shared_from_this<HttpSession<Stream>> {
    static constexpr bool kTls = std::is_same_v<Stream, TlsStream>;

public:
    // `ticket`: its place, in the TLS handshakes until the handshake is done (kTls), else
    // among the viewers' slots; `peer_key`: the sign-in's (ViewerAccess::peerKey).
    HttpSession(HttpHost& host, Stream stream, Admission::Ticket ticket, bool peer_is_loopback,
                std::string peer_key)
        : host_(host)
        , ticket_(std::move(ticket))
        , stream_(std::move(stream))
        , loopback_(peer_is_loopback)
        , peer_key_(std::move(peer_key)) {}

    void start() {
        if constexpr (kTls)
            detect();
        else
            read();
    }

private:
    using Headers = std::vector<std::pair<std::string, std::string>>;

    void detect() {
        beast::get_lowest_layer(stream_).expires_after(host_.options().tls_handshake_timeout);
        beast::async_detect_ssl(
            beast::get_lowest_layer(stream_), buffer_,
            [self = this->shared_from_this()](beast::error_code ec, bool tls) {
                if (ec)
                    return self->tlsFailed(ec);
                if (!tls)
                    return self->refusePlain();
                self->stream_.async_handshake(
                    asio::ssl::stream_base::server, self->buffer_.data(),
                    [self](beast::error_code e, std::size_t used) {
                        if (e)
                            return self->tlsFailed(e);
                        // Out of the handshakes, into a viewer's slot;
                        // none free: closed, as at accept.
                        if (!self->ticket_.handshakeDone())
                            return self->host_.counters().count(
                                Admission::reason(Admission::Refusal::kConnections));
                        self->buffer_.consume(used);
                        self->read();
                    });
            });
    }

    void tlsFailed(beast::error_code ec) {
        if (ec == beast::error::timeout)
            host_.counters().count("TLS handshake timed out");
        else if (ec != asio::error::eof && ec != asio::error::operation_aborted)
            host_.counters().count("TLS handshake failed", ec.message());
    }

    // Bytes that are not a TLS ClientHello: an http:// URL given to a TLS port, most likely.
    // Said in plain HTTP, then closed.
    void refusePlain() {
        host_.counters().count("plain HTTP on the TLS port refused");
        const std::string body = "handd-web: this port speaks HTTPS (https://, wss://)\n";
        auto text = std::make_shared<std::string>(
            "HTTP/1.1 400 Bad Request\r\nContent-Type: text/plain\r\nConnection: close\r\n"
            "Content-Length: " +
            std::to_string(body.size()) + "\r\n\r\n" + body);
        beast::get_lowest_layer(stream_).expires_after(kHttpTimeout);
        asio::async_write(beast::get_lowest_layer(stream_), asio::buffer(*text),
                          [self = this->shared_from_this(), text](beast::error_code, std::size_t) {
                              beast::error_code ignored;
                              beast::get_lowest_layer(self->stream_)
                                  .socket()
                                  .shutdown(tcp::socket::shutdown_send, ignored);
                          });
    }

    void read() {
        parser_.emplace();
        parser_->header_limit(kHeaderLimit);
        parser_->body_limit(kBodyLimit);
        beast::get_lowest_layer(stream_).expires_after(kHttpTimeout);
        http::async_read(stream_, buffer_, *parser_,
                         [self = this->shared_from_this()](beast::error_code ec, std::size_t) {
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
        const std::string_view target(request.target().data(), request.target().size());
        ViewerAccess& access = host_.access();
        const auto now = ViewerAccess::Clock::now();
        if (access.needed(loopback_)) {
            if (request.method() == http::verb::post && target == "/session")
                return signIn(request, now);
            const auto cookie = request[http::field::cookie];
            if (!access.admitted(std::string_view(cookie.data(), cookie.size()), now))
                return signInFirst(request);
        }
        if (ws::is_upgrade(request))
            return upgrade(std::move(request));
        if (request.method() != http::verb::get && request.method() != http::verb::head)
            // A 405 names the methods the target has (RFC 9110 15.5.6).
            return respond(request, http::status::method_not_allowed, "GET only\n", "text/plain",
                           {{"Allow", "GET, HEAD"}});
        // Browsers ask for it whatever the page says (a viewer's other tabs, a bookmark): no
        // icon, and no 404 in the log at every page load.
        if (target == "/favicon.ico")
            return respond(request, http::status::no_content, "", "image/x-icon");
        const StaticFile file = serveStatic(host_.options().roots, target);
        if (file.status != 200)
            host_.counters().count("HTTP " + std::to_string(file.status), loggable(target));
        respond(request, static_cast<http::status>(file.status), file.body, file.content_type);
    }

    // The target as the log shows it: never one that holds the viewer token (a viewer who
    // pasted it into a URL).
    std::string loggable(std::string_view target) const {
        const std::string& token = host_.options().viewer_token;
        if (!token.empty() && target.find(token) != std::string_view::npos)
            return "(a target holding the viewer token, not shown)";
        return std::string(target.substr(0, 120));
    }

    // No live session: the upgrade is refused, a page request gets the sign-in form. Neither
    // logs the target (a token pasted into a URL must not reach the log).
    void signInFirst(const Request& request) {
        if (ws::is_upgrade(request)) {
            host_.counters().count("WebSocket refused: no viewer session");
            return respond(request, http::status::unauthorized,
                           "handd-web: sign in with the viewer token on the page first\n",
                           "text/plain");
        }
        host_.counters().count("HTTP 401: no viewer session");
        const StaticFile form = serveStatic(host_.options().roots, "/login.html");
        respond(request, http::status::unauthorized, form.body, form.content_type);
    }

    void signIn(const Request& request, ViewerAccess::Clock::time_point now) {
        const auto login = host_.access().login(request.body(), peer_key_, now);
        switch (login.outcome) {
        case ViewerAccess::Outcome::Accepted: {
            host_.counters().count("viewer signed in");
            std::string cookie =
                std::string(kSessionCookie) + "=" + login.session +
                "; Path=/; HttpOnly; SameSite=Strict; Max-Age=" +
                std::to_string(std::chrono::seconds(ViewerAccess::kSessionLifetime).count());
            if (kTls)
                cookie += "; Secure";
            return respond(request, http::status::see_other, "signed in\n", "text/plain",
                           {{"Set-Cookie", cookie}, {"Location", "/"}});
        }
        case ViewerAccess::Outcome::Refused:
            host_.counters().count("viewer token refused");
            return respond(request, http::status::forbidden,
                           "handd-web: wrong viewer token (go back to try again)\n", "text/plain");
        case ViewerAccess::Outcome::Limited:
            host_.counters().count("viewer sign-in refused: too many wrong tokens");
            return respond(request, http::status::too_many_requests,
                           "handd-web: too many wrong tokens from here; try again in a few "
                           "seconds\n",
                           "text/plain",
                           {{"Retry-After", std::to_string(ViewerAccess::kFailureWindow.count())}});
        }
    }

    void upgrade(Request request) {
        const auto protocols = request[http::field::sec_websocket_protocol];
        bool ok = request.target() == "/";
        bool found = false;
        http::token_list list(protocols);
        for (const auto& p : list)
            found = found || p == kSubprotocol;
        if (!ok || !found) {
            host_.counters().count("WebSocket refused", "needs / and " + std::string(kSubprotocol));
            return respond(request, http::status::bad_request,
                           std::string("WebSocket: path / and subprotocol ") + kSubprotocol + "\n",
                           "text/plain");
        }
        beast::get_lowest_layer(stream_).expires_never();
        host_.upgrade(std::move(stream_), std::move(request), std::move(ticket_));
    }

    void refuse(http::status status, const char* what, beast::error_code ec) {
        host_.counters().count(std::string("HTTP refused: ") + what, ec.message());
        Request none;
        none.keep_alive(false);
        respond(none, status, std::string(what) + "\n", "text/plain");
    }

    void respond(const Request& request, http::status status, std::string body, const char* type,
                 const Headers& extra = {}) {
        auto res = std::make_shared<http::response<http::string_body>>(status, 11);
        res->set(http::field::server, "handd-web");
        res->set(http::field::content_type, type);
        res->set(http::field::cache_control, "no-cache");
        res->set("X-Content-Type-Options", "nosniff");
        for (const auto& [name, value] : extra)
            res->set(name, value);
        const bool keep = request.keep_alive() && static_cast<int>(status) < 400;
        res->keep_alive(keep);
        const bool head = request.method() == http::verb::head;
        res->body() = std::move(body);
        res->prepare_payload();
        if (head)
            res->body().clear();
        beast::get_lowest_layer(stream_).expires_after(kHttpTimeout);
        auto write = [self = this->shared_from_this(), res, keep](beast::error_code e,
                                                                  std::size_t) {
            if (!e && keep)
                return self->read();
            beast::error_code ignored;
            beast::get_lowest_layer(self->stream_)
                .socket()
                .shutdown(tcp::socket::shutdown_send, ignored);
        };
        http::async_write(stream_, *res, std::move(write));
    }

    HttpHost& host_;
    Admission::Ticket ticket_;
    Stream stream_;
    bool loopback_;
    std::string peer_key_; // ViewerAccess::peerKey() of the peer: whom the sign-in limit counts
    beast::flat_buffer buffer_{kHeaderLimit + kBodyLimit};
    std::optional<http::request_parser<http::string_body>> parser_;
};

} // namespace handd::web
