// The tls:// listeners' OpenSSL context: handd_tls's policy with the [server] files' bytes.
#include "daemon/server/tls_context.hpp"

#include <asio/ssl.hpp>

#include "tls/server_policy.hpp"

namespace handd::server {

TlsContext::TlsContext(TlsPem pem)
    : context_(std::make_unique<asio::ssl::context>(asio::ssl::context::tls_server))
    , pem_(std::move(pem)) {
    tls::configureServer(context_->native_handle(),
                         tls::ServerPem{pem_.cert, pem_.key, pem_.client_ca});
}

TlsContext::~TlsContext() = default;

std::string TlsContext::validityProblem() const {
    return tls::certificateValidityProblem(context_->native_handle());
}

} // namespace handd::server
