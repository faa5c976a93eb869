// The set-up of handd-web's TLS tests: a test PKI, the real daemon with a tls:// listener that
// requires its read token of every TCP client, and the gateway in front of it serving HTTPS
// with a viewer token that every viewer needs (loopback included).
#pragma once

#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include "tests/integration/daemon_process.hpp"
#include "tests/integration/test_pki.hpp"
#include "tests/unit/harness/listen_port.hpp"
#include "tests/web/gateway_process.hpp"
#include "tests/web/ws_client.hpp"

namespace handd::testing {

class WebTls : public ::testing::Test {
protected:
    static constexpr const char* kViewerToken = "viewer-7f3a9c1e5b2d4086a1c3e5f7b9d1f3a5";
    static constexpr const char* kReadToken = "0123456789abcdef0123456789abcdef";

    static void SetUpTestSuite() {
        char tmpl[] = "/tmp/handd-web-tls-XXXXXX";
        ASSERT_NE(mkdtemp(tmpl), nullptr);
        pki_ = std::make_unique<TestPki>(tmpl);
        writeSecret("viewer.token", kViewerToken);
        writeSecret("read.token", kReadToken);
        const std::string config = pki_->dir + "/handd.toml";
        std::ofstream(config) << "[server]\ntls_cert = \"server.pem\"\ntls_key = \"server.key\"\n"
                                 "read_token_file = \"read.token\"\nrequire_read_token = true\n";
        handd_tls_port_ = listenPort();
        daemon_ = std::make_unique<DaemonProcess>(std::vector<std::string>{
            "--config", config, "--listen", "tls://localhost:" + std::to_string(handd_tls_port_)});
        gateway_ = std::make_unique<GatewayProcess>(daemon_->unix(), gatewayTls());
    }
    static void TearDownTestSuite() {
        gateway_.reset();
        daemon_.reset();
        std::filesystem::remove_all(pki_->dir);
        pki_.reset();
    }
    static void writeSecret(const std::string& name, const std::string& token) {
        std::ofstream(pki_->dir + "/" + name) << token << "\n";
        ::chmod((pki_->dir + "/" + name).c_str(), 0600);
    }
    // The gateway's own TLS and its viewer token, required of loopback viewers too; a short
    // handshake deadline, so the test of half-open handshakes waits 1 s for it, not 5.
    static std::vector<std::string> gatewayTls() {
        return {"--tls-cert",
                pki_->cert,
                "--tls-key",
                pki_->key,
                "--viewer-token-file",
                pki_->dir + "/viewer.token",
                "--require-viewer-token",
                "--tls-handshake-timeout",
                "1"};
    }
    static Link trusted() {
        Link link;
        link.tls = true;
        link.ca_file = pki_->ca;
        return link;
    }
    // Signs in with `token` (POST /session, the form's body) and returns the response.
    static std::string signIn(int port, const std::string& token, const Link& link) {
        const std::string body = "token=" + token;
        return exchange(port,
                        "POST /session HTTP/1.1\r\nHost: localhost\r\nContent-Type: "
                        "application/x-www-form-urlencoded\r\nContent-Length: " +
                            std::to_string(body.size()) + "\r\nConnection: close\r\n\r\n" + body,
                        link);
    }
    // A link that carries a fresh session's cookie ("handd_session=ID").
    static Link signedIn(int port) {
        Link link = trusted();
        const std::string response = signIn(port, kViewerToken, link);
        const auto at = response.find("handd_session=");
        if (at == std::string::npos)
            throw std::runtime_error("no session cookie: " + response);
        link.cookie = response.substr(at, response.find(';', at) - at);
        return link;
    }

    static inline std::unique_ptr<TestPki> pki_;
    static inline std::unique_ptr<DaemonProcess> daemon_;
    static inline std::unique_ptr<GatewayProcess> gateway_;
    static inline int handd_tls_port_ = 0;
};

} // namespace handd::testing
