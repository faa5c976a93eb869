// Fuzz target: bytes on a tls:// listener, through the daemon's own TLS context (TlsContext:
// its protocol floor and options). The first byte says where they arrive: even, raw on the
// socket before any handshake (a ClientHello or garbage: the handshake must fail or wait,
// never crash or accept); odd, after a real handshake with an in-process client, encrypted
// by it, so the server's decrypted stream goes through the session's reading (framing and
// decodeClientMessage) as fuzz_protocol checks it.
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>

#include <openssl/ssl.h>
#include <unistd.h>

#include <asio/ssl.hpp>

#include "daemon/server/client_input.hpp"
#include "daemon/server/tls_context.hpp"
#include "tests/fuzz/fuzz_check.hpp"
#include "tests/fuzz/tls_pair.hpp"
#include "wire/framing.hpp"

namespace {

// A self-signed certificate for localhost, made once: its PEM bytes for the TlsContext.
std::unique_ptr<handd::server::TlsContext> makeContext() {
    const std::string dir =
        std::filesystem::temp_directory_path() / ("handd-fuzz-tls-" + std::to_string(::getpid()));
    handd::fuzz::writeSelfSigned(dir);
    const auto slurp = [](const std::string& path) {
        std::ifstream in(path, std::ios::binary);
        return std::string(std::istreambuf_iterator<char>(in), {});
    };
    auto context = std::make_unique<handd::server::TlsContext>(
        handd::server::TlsPem{slurp(dir + "/cert.pem"), slurp(dir + "/key.pem"), {}});
    std::filesystem::remove_all(dir);
    return context;
}

handd::server::TlsContext& context() {
    static const auto made = makeContext();
    return *made;
}

// The session's reading of decrypted bytes: every message checked, a refusal ends it.
void readAsSession(const std::string& bytes) {
    using handd::server::ClientInput;
    const std::size_t limit = 64 * 1024;
    handd::wire::DelimitedReader reader(limit);
    reader.append(bytes.data(), bytes.size());
    bool hello_seen = false;
    for (;;) {
        std::string_view message;
        const auto status = reader.next(message);
        if (status == handd::wire::ReadStatus::NeedMore)
            return;
        if (status != handd::wire::ReadStatus::Message) {
            handd::fuzz::require(
                handd::server::framingError(status, reader.declaredLength(), limit).kind ==
                ClientInput::Kind::Refused);
            return;
        }
        handd::fuzz::require(message.size() <= limit);
        const ClientInput in = handd::server::decodeClientMessage(message, hello_seen);
        if (in.kind == ClientInput::Kind::Refused)
            return;
        hello_seen = hello_seen || in.kind == ClientInput::Kind::Hello;
    }
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using handd::fuzz::Side;
    if (size < 1)
        return 0;
    SSL_CTX* server_ctx = context().context().native_handle();
    Side server(SSL_new(server_ctx));
    SSL_set_accept_state(server.ssl);
    const char* bytes = reinterpret_cast<const char*>(data) + 1;
    const int length = static_cast<int>(size - 1);
    if ((data[0] & 1) == 0) {
        BIO_write(server.in, bytes, length);
        const int r = SSL_do_handshake(server.ssl);
        // Bytes alone never make a session: no client finished a key exchange.
        handd::fuzz::require(r != 1);
        return 0;
    }
    Side client(SSL_new(handd::fuzz::anyServerClient()));
    SSL_set_connect_state(client.ssl);
    handd::fuzz::require(handd::fuzz::handshake(client, server));
    const std::string plain = handd::fuzz::throughTls(client, server, bytes, length);
    handd::fuzz::require(plain.size() == static_cast<std::size_t>(length));
    readAsSession(plain);
    return 0;
}
