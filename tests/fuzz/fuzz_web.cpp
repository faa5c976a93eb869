// Fuzz target: handd-web's reading of client input. The first byte picks the entry point: a
// WebSocket text message through parseClientOp and a connection's Outbox (subscribe, ack,
// unsubscribe, then what it would write), or an HTTP target through serveStatic's checks.
// Anything accepted is within the documented bounds; no file outside the page's folder is
// ever served. With its top bit set, the TLS port (the gateway's context, handd_tls's policy,
// as fuzz_tls drives handd's): raw bytes before any handshake through the port's TLS
// detection and the server's handshake (never a session from bytes alone), or bytes sent by a
// real client after a handshake whose decrypted text is a Cookie header and a sign-in form
// (a session only for the viewer token, and only its cookie admitted).
#include <filesystem>
#include <memory>
#include <string>
#include <utility> // before Asio 1.74's awaitable.hpp

#include <boost/asio/buffer.hpp>
#include <boost/beast/core/detect_ssl.hpp>
#include <openssl/ssl.h>
#include <unistd.h>

#include "clients/web/core/channels.hpp"
#include "clients/web/core/outbox.hpp"
#include "clients/web/core/static_files.hpp"
#include "clients/web/core/viewer_access.hpp"
#include "tests/fuzz/fuzz_check.hpp"
#include "tests/fuzz/tls_pair.hpp"
#include "tls/server_policy.hpp"

namespace {

SSL_CTX* gatewayContext() {
    static SSL_CTX* made = [] {
        const std::string dir = std::filesystem::temp_directory_path() /
                                ("handd-fuzz-web-" + std::to_string(::getpid()));
        handd::fuzz::writeSelfSigned(dir);
        SSL_CTX* ctx = SSL_CTX_new(TLS_server_method());
        handd::tls::configureServer(
            ctx, {dir + "/cert.pem", dir + "/key.pem", "", "--tls-cert", "--tls-key", ""});
        std::filesystem::remove_all(dir);
        return ctx;
    }();
    return made;
}

constexpr const char* kFuzzToken = "fuzz-viewer-token";

void tlsPort(std::uint8_t mode, const char* bytes, int length) {
    using handd::fuzz::require;
    using handd::web::ViewerAccess;
    handd::fuzz::Side server(SSL_new(gatewayContext()));
    SSL_set_accept_state(server.ssl);
    if ((mode & 1) == 0) {
        // What the port's detection says of the first bytes: TLS only after a handshake
        // record's type; a "no" is answered in plain HTTP and never reaches OpenSSL.
        const boost::tribool hello = boost::beast::detail::is_tls_client_hello(
            boost::asio::const_buffer(bytes, static_cast<std::size_t>(length)));
        if (hello)
            require(length > 0 && bytes[0] == 0x16);
        BIO_write(server.in, bytes, length);
        require(SSL_do_handshake(server.ssl) != 1);
        return;
    }
    handd::fuzz::Side client(SSL_new(handd::fuzz::anyServerClient()));
    SSL_set_connect_state(client.ssl);
    require(handd::fuzz::handshake(client, server));
    const std::string plain = handd::fuzz::throughTls(client, server, bytes, length);
    require(plain.size() == static_cast<std::size_t>(length));
    const auto line = plain.find('\n');
    const std::string_view cookie = std::string_view(plain).substr(0, line);
    const std::string_view form =
        line == std::string::npos ? std::string_view() : std::string_view(plain).substr(line + 1);
    ViewerAccess access(kFuzzToken, true);
    const auto now = ViewerAccess::Clock::now();
    require(!access.admitted(cookie, now)); // no session before a sign-in
    std::string given = ViewerAccess::formField(form, "token");
    while (!given.empty() && (given.back() == '\n' || given.back() == '\r' || given.back() == ' '))
        given.pop_back();
    const auto login = access.login(form, cookie, now); // any bytes are a peer key
    require((login.outcome == ViewerAccess::Outcome::Accepted) == (given == kFuzzToken));
    if (login.outcome != ViewerAccess::Outcome::Accepted)
        return require(access.sessions() == 0 && !access.admitted(cookie, now));
    require(login.session.size() == 32 && access.sessions() == 1);
    require(access.admitted(std::string(handd::web::kSessionCookie) + "=" + login.session, now));
    require(access.admitted(cookie, now) ==
            (ViewerAccess::cookie(cookie, handd::web::kSessionCookie) == login.session));
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace handd;
    using namespace handd::web;
    if (size < 1)
        return 0;
    if (data[0] & 0x80) {
        tlsPort(data[0], reinterpret_cast<const char*>(data) + 1, static_cast<int>(size - 1));
        return 0;
    }
    const std::string_view input = fuzz::text(data + 1, size - 1);
    if (data[0] % 2 == 0) {
        const ClientOp op = parseClientOp(input);
        fuzz::require(op.subscribe.size() <= kMaxItemsPerOp);
        fuzz::require(op.unsubscribe.size() <= kMaxItemsPerOp);
        Outbox outbox;
        std::size_t accepted = 0;
        for (const auto& item : op.subscribe) {
            fuzz::require(item.max_rate_hz >= 0.0);
            if (outbox.subscribe(item).empty()) {
                ++accepted;
                fuzz::require(channelFromId(item.channel_id).has_value());
            }
        }
        fuzz::require(accepted <= Outbox::Limits{}.max_subscriptions);
        if (op.kind == ClientOp::Kind::Ack)
            fuzz::require(op.unsubscribe.size() == 1);
        for (const auto id : op.unsubscribe)
            (void)outbox.ack(id);
        auto payload = std::make_shared<Payload>();
        payload->bytes.assign(input.substr(0, 4096));
        for (int c = 1; c <= kChannelCount; ++c)
            fuzz::require(outbox.offer(static_cast<Channel>(c), payload, 0));
        // Every message waiting is written at most once: the outbox empties.
        for (std::size_t i = 0; i < 4 * kMaxItemsPerOp && outbox.next(); ++i) {
        }
        for (const auto id : op.unsubscribe)
            (void)outbox.unsubscribe(id);
        fuzz::require(outbox.queuedBytes() <= Outbox::Limits{}.max_queued_bytes);
        return 0;
    }
    const StaticFile f = serveStatic({HANDD_WEB_PAGE_DIR, HANDD_WEB_PAGE_DIR "/js"}, input);
    fuzz::require(f.status == 200 || f.status == 400 || f.status == 403 || f.status == 404 ||
                  f.status == 413);
    if (f.status == 200) {
        fuzz::require(input.size() <= kMaxTargetBytes);
        fuzz::require(input.find("..") == std::string_view::npos ||
                      input.find('?') < input.find(".."));
        fuzz::require(f.body.size() <= kMaxStaticFileBytes);
    }
    return 0;
}
