// The TLS servers' one OpenSSL policy: protocol floor, options, certificate, key, client CA.
#pragma once

#include <string>

struct ssl_ctx_st;

namespace handd::tls {

// The files of a TLS server and the names its errors give them (a config key, a flag).
struct ServerFiles {
    std::string cert, key, client_ca; // PEM; client_ca empty: no client certificates asked
    std::string cert_name = "tls_cert", key_name = "tls_key", client_ca_name = "tls_client_ca";
};

// Applies the policy to `ctx` (a TLS server context) and loads the files. Throws
// std::runtime_error naming the file and OpenSSL's reason when one is unreadable or the key is
// not the certificate's.
void configureServer(ssl_ctx_st* ctx, const ServerFiles& files);

// OpenSSL's reason for the last error of this thread (and clears the queue).
std::string lastError();

} // namespace handd::tls
