// A TLS session's layer: Asio's ssl::stream over the session's socket.
#include "daemon/server/tls_stream.hpp"

#include <asio/ssl.hpp>
#include <asio/write.hpp>
#include <openssl/err.h>

#include "daemon/server/tls_context.hpp"

namespace handd::server {

struct TlsStream::Impl {
    Impl(Socket& socket, TlsContext& context)
        : stream(socket, context.context()) {}
    asio::ssl::stream<Socket&> stream;
};

TlsStream::TlsStream(Socket& socket, TlsContext& context)
    : impl_(std::make_unique<Impl>(socket, context)) {}

TlsStream::~TlsStream() = default;

void TlsStream::handshake(std::function<void(std::error_code)> done) {
    impl_->stream.async_handshake(asio::ssl::stream_base::server,
                                  [done = std::move(done)](std::error_code ec) { done(ec); });
}

void TlsStream::readSome(asio::mutable_buffer into, Done done) {
    impl_->stream.async_read_some(into,
                                  [done = std::move(done)](std::error_code ec, std::size_t n) {
                                      if (ec == asio::ssl::error::stream_truncated)
                                          ec = asio::error::eof;
                                      done(ec, n);
                                  });
}

void TlsStream::writeSome(asio::const_buffer bytes, Done done) {
    impl_->stream.async_write_some(bytes, std::move(done));
}

std::string TlsStream::describe(const std::error_code& ec) {
    if (ec.category() == asio::error::get_ssl_category()) {
        char text[256];
        ERR_error_string_n(static_cast<unsigned long>(ec.value()), text, sizeof(text));
        return text;
    }
    return ec.message();
}

} // namespace handd::server
