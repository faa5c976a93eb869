// The tls:// listeners' OpenSSL context: the files, the protocol floor, no compression.
#include "daemon/server/tls_context.hpp"

#include <stdexcept>

#include <asio/ssl.hpp>
#include <openssl/err.h>
#include <openssl/ssl.h>

namespace handd::server {

namespace {

std::string opensslReason() {
    const unsigned long e = ERR_get_error();
    ERR_clear_error();
    if (e == 0)
        return "unknown OpenSSL error";
    char text[256];
    ERR_error_string_n(e, text, sizeof(text));
    return text;
}

} // namespace

TlsContext::TlsContext(const std::string& cert_file, const std::string& key_file,
                       const std::string& client_ca_file)
    : context_(std::make_unique<asio::ssl::context>(asio::ssl::context::tls_server)) {
    SSL_CTX* ctx = context_->native_handle();
    // TLS 1.0 and 1.1 are deprecated (RFC 8996).
    SSL_CTX_set_min_proto_version(ctx, TLS1_2_VERSION);
    SSL_CTX_set_options(ctx, SSL_OP_NO_COMPRESSION | SSL_OP_NO_RENEGOTIATION |
                                 SSL_OP_CIPHER_SERVER_PREFERENCE);
    // A frame is written whole or not at all by Asio; the buffer may move between retries.
    SSL_CTX_set_mode(ctx, SSL_MODE_ACCEPT_MOVING_WRITE_BUFFER | SSL_MODE_RELEASE_BUFFERS);
    ERR_clear_error();
    if (SSL_CTX_use_certificate_chain_file(ctx, cert_file.c_str()) != 1)
        throw std::runtime_error("server.tls_cert " + cert_file + ": " + opensslReason());
    if (SSL_CTX_use_PrivateKey_file(ctx, key_file.c_str(), SSL_FILETYPE_PEM) != 1)
        throw std::runtime_error("server.tls_key " + key_file + ": " + opensslReason());
    if (SSL_CTX_check_private_key(ctx) != 1)
        throw std::runtime_error("server.tls_key " + key_file + " is not the key of " + cert_file +
                                 ": " + opensslReason());
    if (client_ca_file.empty())
        return;
    if (SSL_CTX_load_verify_locations(ctx, client_ca_file.c_str(), nullptr) != 1)
        throw std::runtime_error("server.tls_client_ca " + client_ca_file + ": " + opensslReason());
    // The CA names the server sends, so a client with several certificates picks the right.
    SSL_CTX_set_client_CA_list(ctx, SSL_load_client_CA_file(client_ca_file.c_str()));
    SSL_CTX_set_verify(ctx, SSL_VERIFY_PEER | SSL_VERIFY_FAIL_IF_NO_PEER_CERT, nullptr);
}

TlsContext::~TlsContext() = default;

} // namespace handd::server
