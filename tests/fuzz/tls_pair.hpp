// What the TLS fuzz targets share: a self-signed localhost certificate written to files, one TLS
// side over memory BIOs, and a real handshake between an in-process client and a server.
#pragma once

#include <cstdio>
#include <filesystem>
#include <string>

#include <openssl/bio.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/ssl.h>
#include <openssl/x509.h>
#include <unistd.h>

namespace handd::fuzz {

// A self-signed EC certificate for localhost and its key, as PEM files in `dir`.
inline void writeSelfSigned(const std::string& dir) {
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
    Side(const Side&) = delete;
    Side& operator=(const Side&) = delete;
    void sendTo(Side& other) {
        char buf[16384];
        for (int n; (n = BIO_read(out, buf, sizeof(buf))) > 0;)
            BIO_write(other.in, buf, n);
    }
};

// A client that accepts the target's own certificate.
inline SSL_CTX* anyServerClient() {
    static SSL_CTX* x = [] {
        SSL_CTX* c = SSL_CTX_new(TLS_client_method());
        SSL_CTX_set_verify(c, SSL_VERIFY_NONE, nullptr);
        return c;
    }();
    return x;
}

// Runs the handshake between `client` (connect state) and `server` (accept state); true when
// both finished it.
inline bool handshake(Side& client, Side& server) {
    int done = 0;
    for (int round = 0; round < 8 && done != 2; ++round) {
        done = (SSL_do_handshake(client.ssl) == 1) + (SSL_do_handshake(server.ssl) == 1);
        client.sendTo(server);
        server.sendTo(client);
    }
    return done == 2;
}

// `length` bytes written by `client` and read back decrypted by `server`.
inline std::string throughTls(Side& client, Side& server, const char* bytes, int length) {
    if (length > 0 && SSL_write(client.ssl, bytes, length) != length)
        return {};
    client.sendTo(server);
    std::string plain;
    char buf[16384];
    for (int n; (n = SSL_read(server.ssl, buf, sizeof(buf))) > 0;)
        plain.append(buf, static_cast<std::size_t>(n));
    return plain;
}

} // namespace handd::fuzz
