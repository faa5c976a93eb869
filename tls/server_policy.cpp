// The TLS servers' OpenSSL context: the files, the protocol floor, no compression.
#include "tls/server_policy.hpp"

#include <stdexcept>

#include <memory>
#include <vector>

#include <openssl/err.h>
#include <openssl/pem.h>
#include <openssl/ssl.h>
#include <openssl/x509.h>

namespace handd::tls {

std::string lastError() {
    const unsigned long e = ERR_get_error();
    ERR_clear_error();
    if (e == 0)
        return "unknown OpenSSL error";
    char text[256];
    ERR_error_string_n(e, text, sizeof(text));
    return text;
}

namespace {

void applyPolicy(SSL_CTX* ctx) {
    // TLS 1.0 and 1.1 are deprecated (RFC 8996).
    SSL_CTX_set_min_proto_version(ctx, TLS1_2_VERSION);
    SSL_CTX_set_options(ctx, SSL_OP_NO_COMPRESSION | SSL_OP_NO_RENEGOTIATION |
                                 SSL_OP_CIPHER_SERVER_PREFERENCE);
    // A frame is written whole or not at all by Asio; the buffer may move between retries.
    SSL_CTX_set_mode(ctx, SSL_MODE_ACCEPT_MOVING_WRITE_BUFFER | SSL_MODE_RELEASE_BUFFERS);
    ERR_clear_error();
}

struct BioFree {
    void operator()(BIO* b) const { BIO_free(b); }
};
using Bio = std::unique_ptr<BIO, BioFree>;
struct X509Free {
    void operator()(X509* x) const { X509_free(x); }
};
using Cert = std::unique_ptr<X509, X509Free>;

Bio memory(const std::string& bytes) {
    return Bio(BIO_new_mem_buf(bytes.data(), static_cast<int>(bytes.size())));
}

// The passphrase callback: none, so an encrypted key fails instead of prompting on a terminal.
int noPassphrase(char*, int, int, void*) {
    return -1;
}

// Every certificate of `bytes`, in order; the end of the data is no error.
std::vector<Cert> certificates(const std::string& bytes, PemPart part) {
    std::vector<Cert> out;
    Bio bio = memory(bytes);
    ERR_clear_error();
    while (X509* x = PEM_read_bio_X509(bio.get(), nullptr, noPassphrase, nullptr))
        out.emplace_back(x);
    const unsigned long e = ERR_peek_last_error();
    if (!out.empty() && ERR_GET_LIB(e) == ERR_LIB_PEM && ERR_GET_REASON(e) == PEM_R_NO_START_LINE)
        ERR_clear_error();
    else if (e != 0 || out.empty())
        throw PemError(part, (out.empty() ? "no PEM certificate in it (" : "a bad certificate (") +
                                 lastError() + ")");
    return out;
}

std::string timeText(const ASN1_TIME* t) {
    Bio bio(BIO_new(BIO_s_mem()));
    ASN1_TIME_print(bio.get(), t);
    char* data = nullptr;
    const long n = BIO_get_mem_data(bio.get(), &data);
    return std::string(data, static_cast<std::size_t>(n));
}

} // namespace

void configureServer(SSL_CTX* ctx, const ServerPem& pem) {
    applyPolicy(ctx);
    std::vector<Cert> chain = certificates(pem.cert, PemPart::Cert);
    if (SSL_CTX_use_certificate(ctx, chain.front().get()) != 1)
        throw PemError(PemPart::Cert, "not usable: " + lastError());
    SSL_CTX_clear_chain_certs(ctx);
    for (std::size_t i = 1; i < chain.size(); ++i)
        if (SSL_CTX_add1_chain_cert(ctx, chain[i].get()) != 1)
            throw PemError(PemPart::Cert, "chain certificate " + std::to_string(i + 1) +
                                              " not usable: " + lastError());
    {
        Bio bio = memory(pem.key);
        ERR_clear_error();
        EVP_PKEY* key = PEM_read_bio_PrivateKey(bio.get(), nullptr, noPassphrase, nullptr);
        if (!key) {
            const bool encrypted = pem.key.find("ENCRYPTED") != std::string::npos;
            throw PemError(PemPart::Key,
                           std::string(encrypted ? "an encrypted key (handd cannot ask "
                                                   "for its passphrase; "
                                                 : "no PEM private key in it (") +
                               lastError() + ")");
        }
        const int used = SSL_CTX_use_PrivateKey(ctx, key);
        EVP_PKEY_free(key);
        const unsigned long e = ERR_peek_last_error();
        if (used != 1 && ERR_GET_LIB(e) == ERR_LIB_X509 &&
            ERR_GET_REASON(e) == X509_R_KEY_VALUES_MISMATCH)
            throw PemError(PemPart::Key, "not the key of the certificate (" + lastError() + ")");
        if (used != 1)
            throw PemError(PemPart::Key, "not usable: " + lastError());
    }
    if (SSL_CTX_check_private_key(ctx) != 1)
        throw PemError(PemPart::Key, "not the key of the certificate (" + lastError() + ")");
    if (pem.client_ca.empty())
        return;
    std::vector<Cert> cas = certificates(pem.client_ca, PemPart::ClientCa);
    X509_STORE* store = SSL_CTX_get_cert_store(ctx);
    for (const Cert& ca : cas) {
        if (X509_STORE_add_cert(store, ca.get()) != 1)
            throw PemError(PemPart::ClientCa, "not usable: " + lastError());
        // The CA names the server sends, so a client with several certificates picks the right.
        SSL_CTX_add_client_CA(ctx, ca.get());
    }
    SSL_CTX_set_verify(ctx, SSL_VERIFY_PEER | SSL_VERIFY_FAIL_IF_NO_PEER_CERT, nullptr);
}

std::string certificateValidityProblem(SSL_CTX* ctx) {
    X509* cert = SSL_CTX_get0_certificate(ctx);
    if (!cert)
        return "";
    const ASN1_TIME* from = X509_get0_notBefore(cert);
    const ASN1_TIME* to = X509_get0_notAfter(cert);
    const std::string span = "valid " + timeText(from) + " to " + timeText(to);
    // X509_cmp_current_time: -1 when the time is before now, 1 when after.
    if (X509_cmp_current_time(to) < 0)
        return "expired on " + timeText(to) + " (" + span + ")";
    if (X509_cmp_current_time(from) > 0)
        return "not valid before " + timeText(from) + " (" + span + ")";
    return "";
}

void configureServer(SSL_CTX* ctx, const ServerFiles& files) {
    applyPolicy(ctx);
    if (SSL_CTX_use_certificate_chain_file(ctx, files.cert.c_str()) != 1)
        throw std::runtime_error(files.cert_name + " " + files.cert + ": " + lastError());
    if (SSL_CTX_use_PrivateKey_file(ctx, files.key.c_str(), SSL_FILETYPE_PEM) != 1)
        throw std::runtime_error(files.key_name + " " + files.key + ": " + lastError());
    if (SSL_CTX_check_private_key(ctx) != 1)
        throw std::runtime_error(files.key_name + " " + files.key + " is not the key of " +
                                 files.cert + ": " + lastError());
    if (files.client_ca.empty())
        return;
    if (SSL_CTX_load_verify_locations(ctx, files.client_ca.c_str(), nullptr) != 1)
        throw std::runtime_error(files.client_ca_name + " " + files.client_ca + ": " + lastError());
    // The CA names the server sends, so a client with several certificates picks the right.
    SSL_CTX_set_client_CA_list(ctx, SSL_load_client_CA_file(files.client_ca.c_str()));
    SSL_CTX_set_verify(ctx, SSL_VERIFY_PEER | SSL_VERIFY_FAIL_IF_NO_PEER_CERT, nullptr);
}

} // namespace handd::tls
