// Beast's WebSocket client, with reads that time out without closing the stream.
#include "tests/web/ws_client.hpp"

#include <optional>
#include <stdexcept>
#include <tuple>
#include <utility> // before Asio 1.74's awaitable.hpp

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/websocket.hpp>

namespace handd::testing {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace ws = beast::websocket;

struct WsClient::Impl {
    asio::io_context io;
    ws::stream<asio::ip::tcp::socket> stream{io};
    beast::flat_buffer buffer;
    bool pending = false;
    std::optional<beast::error_code> done;
};

WsClient::WsClient(int port, std::vector<std::string> subprotocols, const std::string& path)
    : impl_(new Impl) {
    const asio::ip::tcp::endpoint at(asio::ip::make_address("127.0.0.1"),
                                     static_cast<unsigned short>(port));
    impl_->stream.next_layer().connect(at);
    std::string offered;
    for (const auto& p : subprotocols)
        offered += (offered.empty() ? "" : ", ") + p;
    impl_->stream.set_option(ws::stream_base::decorator([offered](ws::request_type& req) {
        if (!offered.empty())
            req.set(beast::http::field::sec_websocket_protocol, offered);
    }));
    ws::response_type response;
    impl_->stream.handshake(response, "127.0.0.1:" + std::to_string(port), path);
    protocol_ = std::string(response[beast::http::field::sec_websocket_protocol]);
    impl_->stream.read_message_max(64 << 20);
}

WsClient::~WsClient() {
    beast::error_code ignored;
    impl_->stream.next_layer().close(ignored);
    impl_->io.poll();
}

bool WsClient::read(Message& out, std::chrono::milliseconds timeout) {
    if (closed_)
        return false;
    if (!impl_->pending) {
        impl_->pending = true;
        impl_->done.reset();
        impl_->stream.async_read(impl_->buffer,
                                 [this](beast::error_code ec, std::size_t) { impl_->done = ec; });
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
    out.text = impl_->stream.got_text();
    out.data = beast::buffers_to_string(impl_->buffer.data());
    impl_->buffer.consume(impl_->buffer.size());
    return true;
}

void WsClient::sendText(const std::string& text) {
    impl_->stream.text(true);
    impl_->stream.write(asio::buffer(text));
}

void WsClient::sendBinary(const std::string& bytes) {
    impl_->stream.binary(true);
    impl_->stream.write(asio::buffer(bytes));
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
