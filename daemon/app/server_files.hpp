// The [server] table's files: the token files and the TLS files, read and checked as
// configuration before any device or io thread starts, and read again by a reload.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "daemon/app/options.hpp"
#include "daemon/server/tls_context.hpp"
#include "wire/endpoint.hpp"

namespace handd::server {
class Server;
}

namespace handd::app {

// A PEM certificate chain, key or CA bundle larger than this is not one (docs/configuration.md).
inline constexpr std::uint64_t kMaxTlsFileBytes = 1 << 20;

// Permission bits a tls_key may not have: any for others, write for its group. Group read is
// allowed: the key may be shared through a group such as Debian's ssl-cert (0640).
inline constexpr unsigned kRefusedKeyModeBits = 0027;

// "handd.toml: server.tls_key" (the config file that set the key, or "server.tls_key" without
// one); for auth_token_file the flag when --auth-token-file gave it.
std::string serverKeyOrigin(const Options& options, std::string_view key);

// The three TLS files' bytes, each read through os::RegularFile (a FIFO, a directory or a
// device is refused unopened, the size bounded), tls_key refused for a mode with any of
// kRefusedKeyModeBits. Throws config::ConfigError "ORIGIN: PATH: why".
server::TlsPem readTlsFiles(const Options& options);

// The tls:// listeners' context: the files read and loaded (a bad PEM, a key not the
// certificate's: config::ConfigError naming the file and key). Null when no listener is
// tls://. Refused, as a configuration error, too: a tls:// listener without tls_cert and
// tls_key, and tls_cert, tls_key or tls_client_ca set with no tls:// listener (an operator
// who wrote tcp:// for tls:// would believe he had TLS). A certificate not valid now is
// logged as a warning with its dates.
std::shared_ptr<server::TlsContext> loadTls(const Options& options,
                                            const std::vector<wire::Endpoint>& listen);

// At start: the tokens read (readTokenFile, naming each key) into options.server.auth_token
// and read_token, the TLS context into options.server.tls.
void loadServerFiles(Options& options, const std::vector<wire::Endpoint>& listen);

// What a reload found changed in the files themselves (the names unchanged: a new name is a
// restart, reported as one): new tokens, a new TLS context. Read and checked as at start; a
// bad file throws config::ConfigError and the reload fails.
struct ServerFilesChange {
    std::optional<std::string> auth_token, read_token;
    std::shared_ptr<server::TlsContext> tls;
    std::vector<std::string> applied; // "server.auth_token_file: token changed"
    bool any() const { return auth_token || read_token || tls; }
};
ServerFilesChange planServerFiles(const Options& running, const Options& fresh);

// On the main thread: the change given to the server (Server::setTokens, setTls) and kept in
// `running`, each logged "reload: KEY: ..., applied" (never a token's text).
void applyServerFiles(const ServerFilesChange& change, Options& running, server::Server& server);

} // namespace handd::app
