// handd-web: the hand in a browser and in Foxglove-protocol viewers (docs/web.md).
#include <climits>
#include <cstdio>
#include <fstream>
#include <string>

#include <stdlib.h>
#include <unistd.h>

#include <CLI/CLI.hpp>

#include "clients/web/server.hpp"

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
    CLI::App app{"handd-web: HTTP page and foxglove.websocket.v1 gateway in front of handd"};
    handd::web::ServerOptions options;
    options.roots.page = defaultPageDir();
    options.roots.three = HANDD_WEB_THREE_DIR;
    std::string listen = "127.0.0.1:8765";
    int stall_s = 10;
    std::string token_file;
    app.add_option("--connect", options.connect,
                   "handd's endpoint (tcp://HOST:PORT, unix:PATH); default tcp://127.0.0.1:7464");
    app.add_option("--listen", listen, "ADDR:PORT or [V6]:PORT to serve on (port 0: any)")
        ->capture_default_str();
    app.add_option("--token-file", token_file,
                   "handd's control token (its first line), for the status channel's "
                   "StatusRequest: needed over TCP or as another user; nothing else uses it");
    app.add_option("--page-dir", options.roots.page, "the page's files")->capture_default_str();
    app.add_option("--three-dir", options.roots.three, "three.js's folder (Debian's libjs-three)")
        ->capture_default_str();
    app.add_option("--max-connections", options.max_connections,
                   "HTTP and WebSocket connections at once")
        ->capture_default_str()
        ->check(CLI::Range(1, 100000));
    app.add_option("--stall-timeout", stall_s,
                   "seconds a WebSocket may leave its messages undelivered before it is dropped")
        ->capture_default_str()
        ->check(CLI::Range(1, 3600));
    CLI11_PARSE(app, argc, argv);
    options.stall_timeout = std::chrono::seconds(stall_s);
    if (!token_file.empty()) {
        std::ifstream in(token_file);
        if (!in || !std::getline(in, options.status_token)) {
            std::fprintf(stderr, "handd-web: %s: cannot read the token\n", token_file.c_str());
            return 2;
        }
        while (!options.status_token.empty() &&
               (options.status_token.back() == '\r' || options.status_token.back() == ' '))
            options.status_token.pop_back();
    }
    const auto colon = listen.rfind(':');
    if (colon == std::string::npos || colon + 1 == listen.size()) {
        std::fprintf(stderr, "handd-web: --listen wants ADDR:PORT, got %s\n", listen.c_str());
        return 2;
    }
    std::string host = listen.substr(0, colon);
    if (host.size() >= 2 && host.front() == '[' && host.back() == ']')
        host = host.substr(1, host.size() - 2);
    try {
        const int port = std::stoi(listen.substr(colon + 1));
        if (port < 0 || port > 65535)
            throw std::out_of_range("port");
        options.listen_port = static_cast<std::uint16_t>(port);
    } catch (const std::exception&) {
        std::fprintf(stderr, "handd-web: --listen: bad port in %s\n", listen.c_str());
        return 2;
    }
    options.listen_address = host;
    return handd::web::runServer(options);
}
