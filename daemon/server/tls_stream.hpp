// A TLS session's layer over its socket: the server's handshake, reads and writes.
#pragma once

#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <system_error>

#include <asio/buffer.hpp>
#include <asio/generic/stream_protocol.hpp>

namespace handd::server {

class TlsContext;

// Through Asio's ssl::stream on the session's own socket (which the session still shuts
// and closes); one read and one write may run at once, as on the plain socket.
class TlsStream {
public:
    using Socket = asio::generic::stream_protocol::socket;
    using Done = std::function<void(std::error_code, std::size_t)>;

    TlsStream(Socket& socket, TlsContext& context);
    ~TlsStream();
    TlsStream(const TlsStream&) = delete;
    TlsStream& operator=(const TlsStream&) = delete;

    void handshake(std::function<void(std::error_code)> done);
    // A peer that ends the TCP stream without TLS's close_notify is reported as EOF: the
    // session's half-close handling applies (its data is authenticated up to there).
    void readSome(asio::mutable_buffer into, Done done);
    // Some of `bytes` (at most a record's worth): `done` says how many were taken.
    void writeSome(asio::const_buffer bytes, Done done);
    // What a failed handshake said: OpenSSL's reason, more precise than the error code's.
    static std::string describe(const std::error_code& ec);

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

} // namespace handd::server
