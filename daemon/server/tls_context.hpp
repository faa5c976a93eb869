// The TLS side of the tls:// listeners: the server's certificate and key, TLS 1.2 at least.
#pragma once

#include <memory>
#include <string>

namespace asio::ssl {
class context;
}

namespace handd::server {

// The PEM bytes of the [server] files (daemon/app reads them through os::RegularFile).
struct TlsPem {
    std::string cert, key, client_ca; // client_ca empty: no client certificate asked for
    bool operator==(const TlsPem&) const = default;
};

class TlsContext {
public:
    // Loads the PEM certificate chain and its private key, and with `client_ca` the CA every
    // client's certificate must chain to. Throws tls::PemError (tls/server_policy.hpp) saying
    // which of the three is bad and why (OpenSSL's reason).
    explicit TlsContext(TlsPem pem);
    ~TlsContext();
    TlsContext(const TlsContext&) = delete;
    TlsContext& operator=(const TlsContext&) = delete;

    asio::ssl::context& context() { return *context_; }
    // What it was made from: a reload compares the files' bytes now with these.
    const TlsPem& pem() const { return pem_; }
    // Empty when the certificate is valid now; else why not, with its notBefore/notAfter.
    std::string validityProblem() const;

private:
    std::unique_ptr<asio::ssl::context> context_;
    TlsPem pem_;
};

} // namespace handd::server
