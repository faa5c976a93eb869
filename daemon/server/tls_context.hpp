// The TLS side of the tls:// listeners: the server's certificate and key, TLS 1.2 at least.
#pragma once

#include <memory>
#include <string>

namespace asio::ssl {
class context;
}

namespace handd::server {

class TlsContext {
public:
    // Reads the PEM certificate chain and its private key, and with `client_ca_file` the CA
    // every client's certificate must chain to. Throws std::runtime_error naming the file and
    // OpenSSL's reason when one is unreadable or the key is not the certificate's.
    TlsContext(const std::string& cert_file, const std::string& key_file,
               const std::string& client_ca_file = "");
    ~TlsContext();
    TlsContext(const TlsContext&) = delete;
    TlsContext& operator=(const TlsContext&) = delete;

    asio::ssl::context& context() { return *context_; }

private:
    std::unique_ptr<asio::ssl::context> context_;
};

} // namespace handd::server
