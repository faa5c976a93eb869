// The client's TLS over a connected TCP socket: handshake with the server's name checked,
// then reads without waiting and whole writes (OpenSSL, the socket's I/O done here).
#pragma once

#include <chrono>
#include <cstddef>
#include <string>
#include <string_view>

struct ssl_st;
struct ssl_ctx_st;
struct bio_st;

namespace handd::client {

class TlsLink {
public:
    // Handshakes on `fd` (connected; it stays the caller's): the server's certificate must
    // chain to `ca_file` (PEM; empty: the system's trust store) and name `host` (a DNS name,
    // also sent as SNI, or an IP address). Throws std::runtime_error saying why not.
    // `cert_file`/`key_file` (PEM, both or neither): this client's certificate, offered
    // when the server asks for one.
    TlsLink(int fd, const std::string& host, const std::string& ca_file,
            std::chrono::milliseconds timeout, const std::string& cert_file = "",
            const std::string& key_file = "");
    ~TlsLink();
    TlsLink(const TlsLink&) = delete;
    TlsLink& operator=(const TlsLink&) = delete;

    // Decrypted bytes into `into`, as many as are there now (never waits): > 0 bytes, 0 none
    // yet, -1 the connection ended or failed.
    long readSome(char* into, std::size_t size);
    // A readSome stopped because `into` was full: more may be there without the socket
    // becoming readable.
    bool more() const { return more_; }
    // All of `bytes`, waiting for the socket as long as it takes; false (and `error`) when
    // the connection failed.
    bool write(std::string_view bytes, std::string& error);

private:
    // The records OpenSSL made, onto the socket; false when it failed.
    bool flush(std::string& error);
    void release();
    // What the socket has now into OpenSSL: > 0, 0 nothing yet, -1 EOF or error.
    long fill();
    int fd_;
    ssl_ctx_st* ctx_ = nullptr;
    ssl_st* ssl_ = nullptr;
    bio_st* in_ = nullptr;  // owned by ssl_
    bio_st* out_ = nullptr; // owned by ssl_
    bool more_ = false;
};

} // namespace handd::client
