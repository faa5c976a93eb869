// The [server] table's files: the token files and the TLS files, read and checked as
// configuration before any device or io thread starts, and read again by a reload.
#include "daemon/app/server_files.hpp"

#include <algorithm>

#include <sys/stat.h>

#include "config/config_error.hpp"
#include "daemon/app/token_file.hpp"
#include "daemon/log/log.hpp"
#include "daemon/server/server.hpp"
#include "os/regular_file.hpp"
#include "tls/server_policy.hpp"

namespace handd::app {
namespace {

std::string readTlsFile(const Options& options, std::string_view key, const std::string& path,
                        bool is_key) {
    const std::string origin = serverKeyOrigin(options, key);
    try {
        os::RegularFile file(path, kMaxTlsFileBytes, is_key ? "private key" : "PEM file");
        struct stat st {};
        if (is_key && ::fstat(file.fd(), &st) == 0)
            if (const std::string problem =
                    os::permissionProblem(static_cast<unsigned>(st.st_mode), kRefusedKeyModeBits);
                !problem.empty())
                throw config::ConfigError(origin + ": " + path + ": " + problem +
                                          "; a private key must be readable by the daemon's "
                                          "user only: expected 0600, or 0640 for a group such "
                                          "as ssl-cert (chmod 600)");
        return file.readAll();
    } catch (const os::FileError& e) {
        throw config::ConfigError(origin + ": " + e.what());
    }
}

std::shared_ptr<server::TlsContext> makeContext(const Options& options, server::TlsPem pem) {
    try {
        return std::make_shared<server::TlsContext>(std::move(pem));
    } catch (const tls::PemError& e) {
        const auto& s = options.server;
        const auto [key, path] =
            e.part == tls::PemPart::Cert  ? std::pair{"tls_cert", s.tls_cert_file}
            : e.part == tls::PemPart::Key ? std::pair{"tls_key", s.tls_key_file}
                                          : std::pair{"tls_client_ca", s.tls_client_ca_file};
        throw config::ConfigError(serverKeyOrigin(options, key) + ": " + path + ": " + e.what());
    }
}

void warnValidity(const Options& options, const server::TlsContext& tls, std::string_view when) {
    if (const std::string problem = tls.validityProblem(); !problem.empty())
        log::server().warn("{}{}: {}: the certificate {}; every client will refuse it", when,
                           serverKeyOrigin(options, "tls_cert"), options.server.tls_cert_file,
                           problem);
}

} // namespace

std::string serverKeyOrigin(const Options& options, std::string_view key) {
    if (key == "auth_token_file" && !options.auth_token_file_origin.empty())
        return options.auth_token_file_origin;
    const std::string name = "server." + std::string(key);
    return options.config_file.empty() ? name : options.config_file + ": " + name;
}

server::TlsPem readTlsFiles(const Options& options) {
    const auto& s = options.server;
    server::TlsPem pem;
    pem.cert = readTlsFile(options, "tls_cert", s.tls_cert_file, false);
    pem.key = readTlsFile(options, "tls_key", s.tls_key_file, true);
    if (!s.tls_client_ca_file.empty())
        pem.client_ca = readTlsFile(options, "tls_client_ca", s.tls_client_ca_file, false);
    return pem;
}

std::shared_ptr<server::TlsContext> loadTls(const Options& options,
                                            const std::vector<wire::Endpoint>& listen) {
    const auto& s = options.server;
    const bool tls_listener =
        std::any_of(listen.begin(), listen.end(), [](const auto& ep) { return ep.tls; });
    if (!tls_listener) {
        for (const auto& [key, path] : {std::pair{"tls_cert", s.tls_cert_file},
                                        {"tls_key", s.tls_key_file},
                                        {"tls_client_ca", s.tls_client_ca_file}})
            if (!path.empty())
                throw config::ConfigError(
                    serverKeyOrigin(options, key) +
                    ": set, but no listen endpoint is tls:// (a tcp:// one is plaintext); "
                    "write tls://HOST:PORT to serve TLS, or remove the key");
        return nullptr;
    }
    for (const auto& [key, path] :
         {std::pair{"tls_cert", s.tls_cert_file}, {"tls_key", s.tls_key_file}})
        if (path.empty())
            throw config::ConfigError(serverKeyOrigin(options, key) +
                                      ": needed: a listen endpoint is tls:// (" +
                                      options.listen_origin + ")");
    auto tls = makeContext(options, readTlsFiles(options));
    warnValidity(options, *tls, "");
    return tls;
}

void loadServerFiles(Options& options, const std::vector<wire::Endpoint>& listen) {
    if (!options.auth_token_file.empty())
        options.server.auth_token =
            readTokenFile(options.auth_token_file, serverKeyOrigin(options, "auth_token_file"));
    if (!options.read_token_file.empty())
        options.server.read_token =
            readTokenFile(options.read_token_file, serverKeyOrigin(options, "read_token_file"));
    options.server.tls = loadTls(options, listen);
}

ServerFilesChange planServerFiles(const Options& running, const Options& fresh) {
    ServerFilesChange change;
    const auto token = [&](const char* key, const std::string& was_file,
                           const std::string& now_file, const std::string& was,
                           std::optional<std::string>& out) {
        if (now_file.empty() || now_file != was_file)
            return; // none, or a new name: a restart (restartOnly reports it)
        std::string now = readTokenFile(now_file, serverKeyOrigin(fresh, key));
        if (now != was) {
            out = std::move(now);
            change.applied.push_back(std::string("server.") + key + ": token changed");
        }
    };
    token("auth_token_file", running.auth_token_file, fresh.auth_token_file,
          running.server.auth_token, change.auth_token);
    token("read_token_file", running.read_token_file, fresh.read_token_file,
          running.server.read_token, change.read_token);
    // TLS: only when a tls:// listener runs, and with the same three names.
    const auto& a = running.server;
    const auto& b = fresh.server;
    if (!a.tls || a.tls_cert_file != b.tls_cert_file || a.tls_key_file != b.tls_key_file ||
        a.tls_client_ca_file != b.tls_client_ca_file)
        return change;
    server::TlsPem pem = readTlsFiles(fresh);
    const server::TlsPem& was = a.tls->pem();
    if (pem == was)
        return change;
    std::string parts;
    for (const auto& [key, changed] : {std::pair{"server.tls_cert", pem.cert != was.cert},
                                       {"server.tls_key", pem.key != was.key},
                                       {"server.tls_client_ca", pem.client_ca != was.client_ca}})
        if (changed)
            parts += (parts.empty() ? "" : ", ") + std::string(key);
    change.tls = makeContext(fresh, std::move(pem));
    change.applied.push_back(parts + ": changed, for new connections");
    return change;
}

void applyServerFiles(const ServerFilesChange& change, Options& running, server::Server& server) {
    if (change.auth_token)
        running.server.auth_token = *change.auth_token;
    if (change.read_token)
        running.server.read_token = *change.read_token;
    if (change.auth_token || change.read_token)
        server.setTokens(running.server.auth_token, running.server.read_token);
    if (change.tls && server.setTls(change.tls)) {
        running.server.tls = change.tls;
        warnValidity(running, *change.tls, "reload: ");
    }
    for (const std::string& line : change.applied)
        log::config().info("reload: {}, applied", line);
}

} // namespace handd::app
