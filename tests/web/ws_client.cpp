// Beast's WebSocket client, plain or over TLS, with reads that time out without closing the
// stream; raw HTTP exchanges over TLS.
#include "tests/web/ws_client.hpp"

#include <functional>
#include <optional>
#include <stdexcept>
#include <tuple>
#include <utility> // before Asio 1.74's awaitable.hpp

#include <boost/asio.hpp>
#include <boost/asio/ssl.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/websocket.hpp>
#include <boost/beast/websocket/ssl.hpp>
#include <sys/socket.h>

namespace handd::testing {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace ws = beast::websocket;
namespace ssl = asio::ssl;
using tcp = asio::ip::tcp;

namespace {

tcp::endpoint loopback(int port) {
    return {asio::ip::make_address("127.0.0.1"), static_cast<unsigned short>(port)};
}

// Connects to the gateway from the link's source address, or any.
void connectFrom(tcp::socket& socket, int port, const Link& link, beast::error_code& ec) {
    if (!link.source.empty()) {
        socket.open(tcp::v4(), ec);
        if (!ec)
            socket.bind({asio::ip::make_address(link.source), 0}, ec);
        if (ec)
            return;
    }
    socket.connect(loopback(port), ec);
}

// A client context that checks the server's certificate against the link's CA and name.
std::unique_ptr<ssl::context> clientContext(const Link& link) {
    auto ctx = std::make_unique<ssl::context>(ssl::context::tls_client);
    ctx->set_verify_mode(ssl::verify_peer);
    if (!link.ca_file.empty())
        ctx->load_verify_file(link.ca_file);
    return ctx;
}

void handshake(ssl::stream<tcp::socket>& s, const Link& link) {
    SSL_set_tlsext_host_name(s.native_handle(), link.server_name.c_str());
    s.set_verify_callback(ssl::host_name_verification(link.server_name));
    beast::error_code ec;
    s.handshake(ssl::stream_base::client, ec);
    if (ec)
        throw std::runtime_error("TLS handshake: " + ec.message());
}

} // namespace

struct WsClient::Impl {
    asio::io_context io;
    std::unique_ptr<ssl::context> ctx;
    std::optional<ws::stream<tcp::socket>> plain;
    std::optional<ws::stream<ssl::stream<tcp::socket>>> tls;
    beast::flat_buffer buffer;
    bool pending = false;
    std::optional<beast::error_code> done;
    template <class F> auto with(F f) { return tls ? f(*tls) : f(*plain); }
};

WsClient::WsClient(int port, std::vector<std::string> subprotocols, const std::string& path,
                   const Link& link)
    : impl_(new Impl) {
    if (link.tls) {
        impl_->ctx = clientContext(link);
        impl_->tls.emplace(impl_->io, *impl_->ctx);
        impl_->tls->next_layer().next_layer().connect(loopback(port));
        handshake(impl_->tls->next_layer(), link);
    } else {
        impl_->plain.emplace(impl_->io);
        impl_->plain->next_layer().connect(loopback(port));
    }
    std::string offered;
    for (const auto& p : subprotocols)
        offered += (offered.empty() ? "" : ", ") + p;
    const std::string cookie = link.cookie;
    ws::response_type response;
    impl_->with([&](auto& stream) {
        stream.set_option(ws::stream_base::decorator([offered, cookie](ws::request_type& req) {
            if (!offered.empty())
                req.set(beast::http::field::sec_websocket_protocol, offered);
            if (!cookie.empty())
                req.set(beast::http::field::cookie, cookie);
        }));
        stream.handshake(response, "127.0.0.1:" + std::to_string(port), path);
        stream.read_message_max(64 << 20);
    });
    protocol_ = std::string(response[beast::http::field::sec_websocket_protocol]);
}

WsClient::~WsClient() {
    beast::error_code ignored;
    beast::get_lowest_layer(impl_->tls ? impl_->tls->next_layer().next_layer()
                                       : impl_->plain->next_layer())
        .close(ignored);
    impl_->io.poll();
}

bool WsClient::read(Message& out, std::chrono::milliseconds timeout) {
    if (closed_)
        return false;
    if (!impl_->pending) {
        impl_->pending = true;
        impl_->done.reset();
        impl_->with([&](auto& stream) {
            stream.async_read(impl_->buffer,
                              [this](beast::error_code ec, std::size_t) { impl_->done = ec; });
        });
    }
    impl_->io.restart();
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (!impl_->done && std::chrono::steady_clock::now() < deadline)
        impl_->io.run_one_until(deadline);
    if (!impl_->done)
        return false;
    impl_->pending = false;
    if (*impl_->done) {
        closed_ = true;
        return false;
    }
    out.text = impl_->with([](auto& stream) { return stream.got_text(); });
    out.data = beast::buffers_to_string(impl_->buffer.data());
    impl_->buffer.consume(impl_->buffer.size());
    return true;
}

void WsClient::sendText(const std::string& text) {
    impl_->with([&](auto& stream) {
        stream.text(true);
        stream.write(asio::buffer(text));
    });
}

void WsClient::sendBinary(const std::string& bytes) {
    impl_->with([&](auto& stream) {
        stream.binary(true);
        stream.write(asio::buffer(bytes));
    });
}

std::string exchange(int port, const std::string& request, const Link& link, int timeout_ms) {
    asio::io_context io;
    std::unique_ptr<ssl::context> ctx;
    std::optional<ssl::stream<tcp::socket>> tls;
    std::optional<tcp::socket> plain;
    beast::error_code ec;
    if (link.tls) {
        ctx = clientContext(link);
        tls.emplace(io, *ctx);
        connectFrom(tls->next_layer(), port, link, ec);
        if (ec)
            return {};
        handshake(*tls, link);
    } else {
        plain.emplace(io);
        connectFrom(*plain, port, link, ec);
        if (ec)
            return {};
    }
    tcp::socket& socket = tls ? tls->next_layer() : *plain;
    if (tls)
        asio::write(*tls, asio::buffer(request), ec);
    else
        asio::write(*plain, asio::buffer(request), ec);
    std::string response;
    char buffer[16384];
    std::function<void()> next = [&] {
        auto got = [&](beast::error_code e, std::size_t n) {
            response.append(buffer, n);
            if (!e)
                next();
        };
        if (tls)
            tls->async_read_some(asio::buffer(buffer), got);
        else
            plain->async_read_some(asio::buffer(buffer), got);
    };
    next();
    io.run_for(std::chrono::milliseconds(timeout_ms));
    socket.close(ec);
    return response;
}

bool garbageAfterHandshake(int port, const Link& link, const std::string& garbage, int timeout_ms) {
    asio::io_context io;
    const auto ctx = clientContext(link);
    ssl::stream<tcp::socket> tls(io, *ctx);
    tls.next_layer().connect(loopback(port));
    handshake(tls, link);
    const int fd = tls.next_layer().native_handle();
    (void)::send(fd, garbage.data(), garbage.size(), MSG_NOSIGNAL);
    // Whatever the server says (a TLS alert, nothing), it must end the connection.
    char buffer[4096];
    bool closed = false;
    std::function<void()> next = [&] {
        tls.next_layer().async_read_some(asio::buffer(buffer),
                                         [&](beast::error_code e, std::size_t) {
                                             if (e)
                                                 closed = true;
                                             else
                                                 next();
                                         });
    };
    next();
    io.run_for(std::chrono::milliseconds(timeout_ms));
    return closed;
}

std::string clientHello(const std::string& server_name) {
    SSL_CTX* ctx = SSL_CTX_new(TLS_client_method());
    SSL* s = SSL_new(ctx);
    BIO* in = BIO_new(BIO_s_mem());
    BIO* out = BIO_new(BIO_s_mem());
    SSL_set_bio(s, in, out);
    SSL_set_tlsext_host_name(s, server_name.c_str());
    SSL_set_connect_state(s);
    (void)SSL_do_handshake(s); // wants the server's answer; the hello is in `out`
    std::string hello;
    char buffer[4096];
    for (int n; (n = BIO_read(out, buffer, sizeof buffer)) > 0;)
        hello.append(buffer, static_cast<std::size_t>(n));
    SSL_free(s);
    SSL_CTX_free(ctx);
    return hello;
}

std::string subscribeJson(const std::vector<std::tuple<int, int, double>>& subscriptions) {
    std::string s = R"({"op":"subscribe","subscriptions":[)";
    for (std::size_t i = 0; i < subscriptions.size(); ++i) {
        const auto& [id, channel, rate] = subscriptions[i];
        s += (i ? "," : "") + std::string("{\"id\":") + std::to_string(id) +
             ",\"channelId\":" + std::to_string(channel);
        if (rate > 0)
            s += ",\"maxRateHz\":" + std::to_string(rate);
        s += "}";
    }
    return s + "]}";
}

} // namespace handd::testing
