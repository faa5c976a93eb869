// The TLS servers' OpenSSL context: the files, the protocol floor, no compression.
#include "tls/server_policy.hpp"

#include <stdexcept>

#include <openssl/err.h>
#include <openssl/ssl.h>

namespace handd::tls {

std::string lastError() {
    const unsigned long e = ERR_get_error();
    ERR_clear_error();
    if (e == 0)
        return "unknown OpenSSL error";
    char text[256];
    ERR_error_string_n(e, text, sizeof(text));
    return text;
}

void configureServer(SSL_CTX* ctx, const ServerFiles& files) {
    // TLS 1.0 and 1.1 are deprecated (RFC 8996).
    SSL_CTX_set_min_proto_version(ctx, TLS1_2_VERSION);
    SSL_CTX_set_options(ctx, SSL_OP_NO_COMPRESSION | SSL_OP_NO_RENEGOTIATION |
                                 SSL_OP_CIPHER_SERVER_PREFERENCE);
    // A frame is written whole or not at all by Asio; the buffer may move between retries.
    SSL_CTX_set_mode(ctx, SSL_MODE_ACCEPT_MOVING_WRITE_BUFFER | SSL_MODE_RELEASE_BUFFERS);
    ERR_clear_error();
    if (SSL_CTX_use_certificate_chain_file(ctx, files.cert.c_str()) != 1)
        throw std::runtime_error(files.cert_name + " " + files.cert + ": " + lastError());
    if (SSL_CTX_use_PrivateKey_file(ctx, files.key.c_str(), SSL_FILETYPE_PEM) != 1)
        throw std::runtime_error(files.key_name + " " + files.key + ": " + lastError());
    if (SSL_CTX_check_private_key(ctx) != 1)
        throw std::runtime_error(files.key_name + " " + files.key + " is not the key of " +
                                 files.cert + ": " + lastError());
    if (files.client_ca.empty())
        return;
    if (SSL_CTX_load_verify_locations(ctx, files.client_ca.c_str(), nullptr) != 1)
        throw std::runtime_error(files.client_ca_name + " " + files.client_ca + ": " + lastError());
    // The CA names the server sends, so a client with several certificates picks the right.
    SSL_CTX_set_client_CA_list(ctx, SSL_load_client_CA_file(files.client_ca.c_str()));
    SSL_CTX_set_verify(ctx, SSL_VERIFY_PEER | SSL_VERIFY_FAIL_IF_NO_PEER_CERT, nullptr);
}

} // namespace handd::tls
