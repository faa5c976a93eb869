// handd-web: the hand in a browser and in Foxglove-protocol viewers (docs/web.md).
#include <charconv>
#include <climits>
#include <cstdio>
#include <filesystem>
#include <string>
#include <system_error>
#include <tuple>

#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

#include <CLI/CLI.hpp>

#include "clients/flags/command_line.hpp"
#include "clients/web/core/secret_files.hpp"
#include "clients/web/server.hpp"
#include "handd/client.hpp"

namespace {

// The installed page when this binary is the installed one, else the source tree's (a build).
std::string defaultPageDir() {
    char exe[PATH_MAX];
    const ssize_t n = ::readlink("/proc/self/exe", exe, sizeof exe - 1);
    if (n > 0) {
        const std::string path(exe, static_cast<std::size_t>(n));
        if (path.rfind(std::string(HANDD_WEB_BINDIR) + "/", 0) == 0)
            return HANDD_WEB_PAGE_INSTALLED;
    }
    return HANDD_WEB_PAGE_DIR;
}

} // namespace

int main(int argc, char** argv) {
    namespace flags = handd::client_flags;
    CLI::App app{"handd-web: HTTP page and foxglove.websocket.v1 gateway in front of handd"};
    flags::addVersionFlag(app, "handd-web");
    handd::web::ServerOptions options;
    options.roots.page = defaultPageDir();
    options.roots.three = HANDD_WEB_THREE_DIR;
    std::string listen = "127.0.0.1:8765";
    int stall_s = 10;
    std::string token_file, read_token_file, viewer_token_file;
    app.add_option("--connect", options.connect,
                   "handd's endpoint (tcp://HOST:PORT, tls://HOST:PORT, unix:PATH); default "
                   "tcp://127.0.0.1:7464");
    app.add_option("--tls-ca", options.tls_ca_file,
                   "the CA file (PEM) a tls:// handd's certificate must chain to; default: the "
                   "system's trust store");
    app.add_option("--read-token-file", read_token_file,
                   "handd's read token (its first line), for a handd with read_token_file");
    app.add_option("--tls-cert", options.tls_cert_file,
                   "this gateway's certificate chain (PEM): serve HTTPS and WSS");
    app.add_option("--tls-key", options.tls_key_file, "the private key (PEM) of --tls-cert");
    int handshake_s = 5;
    app.add_option("--tls-handshake-timeout", handshake_s,
                   "seconds from accept to the end of a TLS handshake, then closed")
        ->capture_default_str()
        ->check(flags::integerIn(1, 60));
    app.add_option("--viewer-token-file", viewer_token_file,
                   "the viewer token (its first line): viewers beyond loopback sign in with it "
                   "for a session cookie");
    app.add_flag("--require-viewer-token", options.require_viewer_token,
                 "loopback viewers need the viewer token too (behind a proxy or tunnel)");
    app.add_flag("--allow-anonymous", options.allow_anonymous,
                 "listen beyond loopback without a viewer token: anyone who reaches the port can "
                 "watch");
    app.add_option("--listen", listen, "ADDR:PORT or [V6]:PORT to serve on (port 0: any)")
        ->capture_default_str();
    app.add_option("--token-file", token_file,
                   "handd's control token (its first line), for the status channel's "
                   "StatusRequest: needed over TCP or as another user; nothing else uses it");
    auto* page_dir =
        app.add_option("--page-dir", options.roots.page, "the page's files")->capture_default_str();
    auto* three_dir = app.add_option("--three-dir", options.roots.three,
                                     "three.js's folder (Debian's libjs-three)")
                          ->capture_default_str();
    app.add_option("--max-connections", options.max_connections,
                   "HTTP and WebSocket connections at once")
        ->capture_default_str()
        ->check(flags::integerIn(1, 100000));
    app.add_option("--max-connections-per-peer", options.max_connections_per_peer,
                   "one peer's connections (an address; on loopback, a local user), TLS "
                   "handshakes included; more are closed at accept")
        ->capture_default_str()
        ->check(flags::integerIn(1, 100000));
    app.add_option("--max-handshakes", options.max_handshakes,
                   "TLS handshakes in progress at once, apart from --max-connections")
        ->capture_default_str()
        ->check(flags::integerIn(1, 100000));
    app.add_option("--stall-timeout", stall_s,
                   "seconds a WebSocket may leave its messages undelivered before it is dropped")
        ->capture_default_str()
        ->check(flags::integerIn(1, 3600));
    if (const auto exit = flags::parseCommandLine(app, argc, argv, "handd-web"))
        return *exit;
    // A daemon that is down is waited for; an endpoint that can never parse would be retried
    // as if it were, forever, so it is refused here.
    if (const std::string problem = flags::endpointProblem(options.connect); !problem.empty()) {
        std::fprintf(stderr, "handd-web: --connect: %s\n", problem.c_str());
        return flags::kUsageExit;
    }
    // A missing page folder would serve a 404 for every request.
    if (page_dir->count() && !std::filesystem::is_directory(options.roots.page)) {
        std::fprintf(stderr, "handd-web: --page-dir %s: not a folder\n",
                     options.roots.page.c_str());
        return flags::kUsageExit;
    }
    // Without three.js the page loads blank, its only sign a module error in the browser.
    if (!std::filesystem::is_directory(options.roots.three)) {
        std::fprintf(stderr, "handd-web: --three-dir %s: not a folder%s\n",
                     options.roots.three.c_str(),
                     three_dir->count() ? "" : " (install libjs-three, or give --three-dir)");
        return flags::kUsageExit;
    }
    options.stall_timeout = std::chrono::seconds(stall_s);
    options.tls_handshake_timeout = std::chrono::seconds(handshake_s);
    // handd's rules for its own token files (docs/configuration.md): mode 0600 or stricter,
    // at least 128 bits; the viewer token's rate limit assumes as much (docs/web.md).
    const std::tuple<const char*, const std::string*, std::string*> tokens[] = {
        {"--token-file", &token_file, &options.status_token},
        {"--read-token-file", &read_token_file, &options.read_token},
        {"--viewer-token-file", &viewer_token_file, &options.viewer_token}};
    for (const auto& [flag, file, token] : tokens) {
        if (file->empty())
            continue;
        try {
            *token = handd::web::readSecretTokenFile(*file);
        } catch (const std::exception& e) {
            std::fprintf(stderr, "handd-web: %s %s\n", flag, e.what());
            return flags::kUsageExit;
        }
    }
    if (options.tls_cert_file.empty() != options.tls_key_file.empty()) {
        std::fprintf(stderr, "handd-web: --tls-cert and --tls-key go together\n");
        return 2;
    }
    if (!options.tls_key_file.empty()) {
        if (const std::string problem = handd::web::keyFileProblem(options.tls_key_file);
            !problem.empty()) {
            std::fprintf(stderr, "handd-web: --tls-key %s: %s\n", options.tls_key_file.c_str(),
                         problem.c_str());
            return flags::kUsageExit;
        }
    }
    if (options.require_viewer_token && options.viewer_token.empty()) {
        std::fprintf(stderr, "handd-web: --require-viewer-token needs --viewer-token-file\n");
        return 2;
    }
    const auto colon = listen.rfind(':');
    if (colon == std::string::npos || colon + 1 == listen.size()) {
        std::fprintf(stderr, "handd-web: --listen wants ADDR:PORT, got %s\n", listen.c_str());
        return 2;
    }
    std::string host = listen.substr(0, colon);
    if (host.size() >= 2 && host.front() == '[' && host.back() == ']')
        host = host.substr(1, host.size() - 2);
    // Digits only, all of them: stoi would take "17125oops" or "+1" as a port.
    const std::string port_text = listen.substr(colon + 1);
    unsigned port = 0;
    const auto [end, error] =
        std::from_chars(port_text.data(), port_text.data() + port_text.size(), port);
    if (error != std::errc{} || end != port_text.data() + port_text.size() || port > 65535) {
        std::fprintf(stderr, "handd-web: --listen: bad port in %s\n", listen.c_str());
        return 2;
    }
    options.listen_port = static_cast<std::uint16_t>(port);
    options.listen_address = host;
    return handd::web::runServer(options);
}
