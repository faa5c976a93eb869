// Fuzz target: bytes on a tls:// listener, through the daemon's own TLS context (TlsContext:
// its protocol floor and options). The first byte says where they arrive: even, raw on the
// socket before any handshake (a ClientHello or garbage: the handshake must fail or wait,
// never crash or accept); odd, after a real handshake with an in-process client, encrypted
// by it, so the server's decrypted stream goes through the session's reading (framing and
// decodeClientMessage) as fuzz_protocol checks it.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

#include <openssl/bio.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/ssl.h>
#include <openssl/x509.h>
#include <unistd.h>

#include <asio/ssl.hpp>

#include "daemon/server/client_input.hpp"
#include "daemon/server/tls_context.hpp"
#include "tests/fuzz/fuzz_check.hpp"
#include "wire/framing.hpp"

namespace {

// A self-signed EC certificate for localhost, made once and written where TlsContext reads.
std::unique_ptr<handd::server::TlsContext> makeContext() {
    const std::string dir =
        std::filesystem::temp_directory_path() / ("handd-fuzz-tls-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    EVP_PKEY* key = EVP_EC_gen("P-256");
    X509* cert = X509_new();
    ASN1_INTEGER_set(X509_get_serialNumber(cert), 1);
    X509_gmtime_adj(X509_getm_notBefore(cert), 0);
    X509_gmtime_adj(X509_getm_notAfter(cert), 86400);
    X509_set_pubkey(cert, key);
    X509_NAME_add_entry_by_txt(X509_get_subject_name(cert), "CN", MBSTRING_ASC,
                               reinterpret_cast<const unsigned char*>("localhost"), -1, -1, 0);
    X509_set_issuer_name(cert, X509_get_subject_name(cert));
    X509_sign(cert, key, EVP_sha256());
    FILE* c = std::fopen((dir + "/cert.pem").c_str(), "w");
    PEM_write_X509(c, cert);
    std::fclose(c);
    FILE* k = std::fopen((dir + "/key.pem").c_str(), "w");
    PEM_write_PrivateKey(k, key, nullptr, nullptr, 0, nullptr, nullptr);
    std::fclose(k);
    X509_free(cert);
    EVP_PKEY_free(key);
    auto context = std::make_unique<handd::server::TlsContext>(dir + "/cert.pem", dir + "/key.pem");
    std::filesystem::remove_all(dir);
    return context;
}

handd::server::TlsContext& context() {
    static const auto made = makeContext();
    return *made;
}

// One side over memory BIOs: what it writes waits in `out` for the other side.
struct Side {
    SSL* ssl;
    BIO* in = BIO_new(BIO_s_mem());
    BIO* out = BIO_new(BIO_s_mem());
    explicit Side(SSL* s)
        : ssl(s) {
        BIO_set_mem_eof_return(in, -1);
        SSL_set_bio(ssl, in, out);
    }
    ~Side() { SSL_free(ssl); }
    void sendTo(Side& other) {
        char buf[16384];
        for (int n; (n = BIO_read(out, buf, sizeof(buf))) > 0;)
            BIO_write(other.in, buf, n);
    }
};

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
    static SSL_CTX* client_ctx = [] {
        SSL_CTX* x = SSL_CTX_new(TLS_client_method());
        SSL_CTX_set_verify(x, SSL_VERIFY_NONE, nullptr); // the target's own certificate
        return x;
    }();
    Side client(SSL_new(client_ctx));
    SSL_set_connect_state(client.ssl);
    int done = 0;
    for (int round = 0; round < 8 && done != 2; ++round) {
        done = (SSL_do_handshake(client.ssl) == 1) + (SSL_do_handshake(server.ssl) == 1);
        client.sendTo(server);
        server.sendTo(client);
    }
    handd::fuzz::require(done == 2);
    if (length > 0)
        handd::fuzz::require(SSL_write(client.ssl, bytes, length) == length);
    client.sendTo(server);
    std::string plain;
    char buf[16384];
    for (int n; (n = SSL_read(server.ssl, buf, sizeof(buf))) > 0;)
        plain.append(buf, static_cast<std::size_t>(n));
    handd::fuzz::require(plain.size() == static_cast<std::size_t>(length));
    readAsSession(plain);
    return 0;
}
