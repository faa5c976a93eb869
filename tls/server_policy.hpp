// The TLS servers' one OpenSSL policy: protocol floor, options, certificate, key, client CA.
#pragma once

#include <stdexcept>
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

// The same policy with the files' bytes, read by the caller (handd reads them through
// os::RegularFile, so a FIFO or a directory is refused before OpenSSL sees it).
struct ServerPem {
    std::string cert, key, client_ca; // PEM; client_ca empty: no client certificates asked
};

// Which of the three a PemError is about, for the caller to name its file and key.
enum class PemPart { Cert, Key, ClientCa };
class PemError : public std::runtime_error {
public:
    PemError(PemPart p, const std::string& what)
        : std::runtime_error(what)
        , part(p) {}
    PemPart part;
};

// Applies the policy to `ctx` and loads the PEM bytes: the certificate chain (the first
// certificate the server's, the others its chain), the private key (an encrypted one is
// refused: nobody is there to type its passphrase) and, with client_ca, every CA certificate
// in it as the trust anchors and the CA names sent to clients. Throws PemError with the reason
// ("no certificate in it (...)", "the key is not the certificate's (...)").
void configureServer(ssl_ctx_st* ctx, const ServerPem& pem);

// Empty when the certificate `ctx` serves is valid now; else "expired on notAfter (valid
// notBefore to notAfter)" or "not valid before notBefore (valid ... to ...)".
std::string certificateValidityProblem(ssl_ctx_st* ctx);

// OpenSSL's reason for the last error of this thread (and clears the queue).
std::string lastError();

} // namespace handd::tls
