// The tls:// listeners' OpenSSL context: handd_tls's policy with the [server] files.
#include "daemon/server/tls_context.hpp"

#include <asio/ssl.hpp>

#include "tls/server_policy.hpp"

namespace handd::server {

TlsContext::TlsContext(const std::string& cert_file, const std::string& key_file,
                       const std::string& client_ca_file)
    : context_(std::make_unique<asio::ssl::context>(asio::ssl::context::tls_server)) {
    tls::configureServer(context_->native_handle(),
                         {cert_file, key_file, client_ca_file, "server.tls_cert", "server.tls_key",
                          "server.tls_client_ca"});
}

TlsContext::~TlsContext() = default;

} // namespace handd::server
