// The client's TLS: OpenSSL on memory BIOs, the socket read and written here (MSG_NOSIGNAL:
// a closed server is an error to report, not a SIGPIPE in the user's program).
#include "clients/lib/tls_link.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>

#include <arpa/inet.h>
#include <openssl/err.h>
#include <openssl/ssl.h>
#include <openssl/x509v3.h>
#include <poll.h>
#include <sys/socket.h>

namespace handd::client {

namespace {

using Clock = std::chrono::steady_clock;

std::string opensslReason() {
    const unsigned long e = ERR_get_error();
    ERR_clear_error();
    if (e == 0)
        return "connection closed";
    char text[256];
    ERR_error_string_n(e, text, sizeof(text));
    return text;
}

bool waitFor(int fd, short events, int ms) {
    pollfd p{fd, events, 0};
    for (;;) {
        const int r = ::poll(&p, 1, ms);
        if (r < 0 && errno == EINTR)
            continue;
        return r > 0;
    }
}

bool isAddress(const std::string& host) {
    unsigned char buf[16];
    return inet_pton(AF_INET, host.c_str(), buf) == 1 ||
           inet_pton(AF_INET6, host.c_str(), buf) == 1;
}

} // namespace

TlsLink::TlsLink(int fd, const std::string& host, const std::string& ca_file,
                 std::chrono::milliseconds timeout, const std::string& cert_file,
                 const std::string& key_file)
    : fd_(fd) {
    auto fail = [&](const std::string& what) {
        release(); // a throwing constructor runs no destructor
        throw std::runtime_error("TLS: " + what);
    };
    ERR_clear_error();
    ctx_ = SSL_CTX_new(TLS_client_method());
    if (!ctx_)
        fail(opensslReason());
    SSL_CTX_set_min_proto_version(ctx_, TLS1_2_VERSION);
    SSL_CTX_set_verify(ctx_, SSL_VERIFY_PEER, nullptr);
    const int loaded = ca_file.empty()
                           ? SSL_CTX_set_default_verify_paths(ctx_)
                           : SSL_CTX_load_verify_locations(ctx_, ca_file.c_str(), nullptr);
    if (loaded != 1)
        fail("CA file " + (ca_file.empty() ? std::string("(the system's)") : ca_file) + ": " +
             opensslReason());
    if (!cert_file.empty() &&
        (SSL_CTX_use_certificate_chain_file(ctx_, cert_file.c_str()) != 1 ||
         SSL_CTX_use_PrivateKey_file(ctx_, key_file.c_str(), SSL_FILETYPE_PEM) != 1 ||
         SSL_CTX_check_private_key(ctx_) != 1))
        fail("client certificate " + cert_file + " / key " + key_file + ": " + opensslReason());
    ssl_ = SSL_new(ctx_);
    if (!ssl_)
        fail(opensslReason());
    in_ = BIO_new(BIO_s_mem());
    out_ = BIO_new(BIO_s_mem());
    BIO_set_mem_eof_return(in_, -1); // empty: "retry", not EOF
    SSL_set_bio(ssl_, in_, out_);
    if (isAddress(host)) {
        X509_VERIFY_PARAM_set1_ip_asc(SSL_get0_param(ssl_), host.c_str());
    } else {
        SSL_set_tlsext_host_name(ssl_, host.c_str());
        SSL_set1_host(ssl_, host.c_str());
    }
    SSL_set_connect_state(ssl_);
    const auto deadline = Clock::now() + timeout;
    std::string error;
    for (;;) {
        const int r = SSL_do_handshake(ssl_);
        if (!flush(error))
            fail("handshake: " + error);
        if (r == 1)
            break;
        const int e = SSL_get_error(ssl_, r);
        if (e != SSL_ERROR_WANT_READ) {
            const long verify = SSL_get_verify_result(ssl_);
            if (verify != X509_V_OK)
                fail("the server's certificate is refused: " +
                     std::string(X509_verify_cert_error_string(verify)));
            fail("handshake: " + opensslReason());
        }
        const auto left =
            std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
        if (left.count() <= 0 || !waitFor(fd_, POLLIN, static_cast<int>(left.count())))
            fail("no handshake within the timeout");
        if (fill() < 0)
            fail("the server closed the connection during the handshake (not a TLS endpoint, "
                 "or it refused this client)");
    }
}

TlsLink::~TlsLink() {
    release();
}

void TlsLink::release() {
    if (ssl_)
        SSL_free(ssl_); // and its BIOs
    if (ctx_)
        SSL_CTX_free(ctx_);
    ssl_ = nullptr;
    ctx_ = nullptr;
}

bool TlsLink::flush(std::string& error) {
    char buf[16384];
    for (;;) {
        const int n = BIO_read(out_, buf, sizeof(buf));
        if (n <= 0)
            return true;
        for (int sent = 0; sent < n;) {
            const ssize_t w = ::send(fd_, buf + sent, static_cast<std::size_t>(n - sent),
                                     MSG_NOSIGNAL | MSG_DONTWAIT);
            if (w > 0) {
                sent += static_cast<int>(w);
                continue;
            }
            if (w < 0 && errno == EINTR)
                continue;
            if (w < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
                waitFor(fd_, POLLOUT, -1);
                continue;
            }
            error = w < 0 ? std::string(std::strerror(errno)) : "connection closed";
            return false;
        }
    }
}

long TlsLink::fill() {
    char buf[16384];
    for (;;) {
        const ssize_t n = ::recv(fd_, buf, sizeof(buf), MSG_DONTWAIT);
        if (n > 0) {
            BIO_write(in_, buf, static_cast<int>(n));
            return n;
        }
        if (n < 0 && errno == EINTR)
            continue;
        if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK))
            return 0;
        return -1;
    }
}

long TlsLink::readSome(char* into, std::size_t size) {
    more_ = false;
    std::size_t got = 0;
    std::string ignored;
    while (got < size) {
        const int r = SSL_read(ssl_, into + got,
                               static_cast<int>(std::min<std::size_t>(size - got, 1 << 30)));
        flush(ignored); // a post-handshake message may want an answer
        if (r > 0) {
            got += static_cast<std::size_t>(r);
            continue;
        }
        if (SSL_get_error(ssl_, r) != SSL_ERROR_WANT_READ)
            return got > 0 ? static_cast<long>(got) : -1;
        const long n = fill();
        if (n > 0)
            continue;
        if (n < 0)
            return got > 0 ? static_cast<long>(got) : -1;
        return static_cast<long>(got);
    }
    more_ = true;
    return static_cast<long>(got);
}

bool TlsLink::write(std::string_view bytes, std::string& error) {
    if (bytes.empty())
        return true;
    ERR_clear_error();
    // Into the memory BIO whole (it grows); then onto the socket.
    if (SSL_write(ssl_, bytes.data(), static_cast<int>(bytes.size())) <= 0) {
        error = opensslReason();
        return false;
    }
    return flush(error);
}

} // namespace handd::client
