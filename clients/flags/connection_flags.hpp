// The connection flags handlog, handview and handctl share: one set of names and one wording.
#pragma once

#include <string>

#include <CLI/CLI.hpp>

namespace handd::client_flags {

// Where each parsed value goes.
struct ConnectionTargets {
    std::string& connect;
    std::string& tls_cert;
    std::string& tls_key;
    std::string& tls_ca;
    std::string& read_token_file;
};

// --connect, --tls-cert, --tls-key, --tls-ca and --read-token-file. `connect_default`: what
// an absent --connect means; `read_token_note`: the client's own words on that file (may be
// empty). Returns --connect, for the client's excludes().
inline CLI::Option* addConnectionFlags(CLI::App& app, const ConnectionTargets& to,
                                       const std::string& connect_default,
                                       const std::string& read_token_note = "") {
    CLI::Option* connect = app.add_option(
        "--connect", to.connect,
        "endpoint: tcp://HOST:PORT, tls://HOST:PORT or unix:PATH (default: " + connect_default +
            ")");
    app.add_option("--tls-cert", to.tls_cert,
                   "tls://: this client's certificate (PEM), for a daemon that asks for one");
    app.add_option("--tls-key", to.tls_key, "tls://: the private key of --tls-cert (PEM)");
    app.add_option("--tls-ca", to.tls_ca,
                   "tls://: PEM file of the CA the daemon's certificate must chain to "
                   "(default: the system's trust store)");
    app.add_option("--read-token-file", to.read_token_file,
                   "file whose first line is the daemon's read token" +
                       (read_token_note.empty() ? std::string() : " (" + read_token_note + ")"));
    return connect;
}

} // namespace handd::client_flags
