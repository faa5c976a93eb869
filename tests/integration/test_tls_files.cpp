// The [server] files through the real handd (tls.md #2, #4-#7, #9): TLS files read as
// configuration (a FIFO, a directory, a world-readable key, a bad PEM, a missing key: exit 2
// at once, naming the config file and key), TLS keys with no tls:// listener refused, an
// expired certificate warned of, a reload that rotates a token and renews the certificate in
// place, and a TLS client refused by a full budget told so.
#include <chrono>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <thread>

#include <csignal>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "handd/client.hpp"
#include "tests/integration/daemon_process.hpp"
#include "tests/integration/test_pki.hpp"
#include "tests/unit/harness/listen_port.hpp"

namespace handd {
namespace {

using namespace std::chrono_literals;
using testing::DaemonProcess;
using testing::TestPki;

constexpr const char* kToken = "0123456789abcdef0123456789abcdef";
constexpr const char* kToken2 = "fedcba9876543210fedcba9876543210";

class TlsFiles : public ::testing::Test {
protected:
    void SetUp() override {
        char tmpl[] = "/tmp/handd-tlsfiles-XXXXXX";
        ASSERT_NE(mkdtemp(tmpl), nullptr);
        pki_ = std::make_unique<TestPki>(tmpl);
        dir_ = tmpl;
    }
    void TearDown() override { std::filesystem::remove_all(dir_); }

    std::string write(const std::string& name, const std::string& text, mode_t mode = 0600) {
        const std::string path = dir_ + "/" + name;
        std::ofstream(path) << text;
        ::chmod(path.c_str(), mode);
        return path;
    }
    std::string config(const std::string& server_lines) {
        return write("h.toml", "[server]\n" + server_lines);
    }
    // handd run to its end (--duration), under a 5 s timeout: its output and exit status
    // (124/137: the timeout had to stop it).
    std::string runHandd(const std::string& cfg, const std::string& listen, int& status) {
        const std::string out =
            testing::runCommand("timeout -k 1 5 " + std::string(HANDD_BIN) + " --config " + cfg +
                                    " --listen " + listen + " --listen unix:" + dir_ +
                                    "/h.sock --duration 0.3 --log-target stderr 2>&1",
                                status);
        status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
        return out;
    }
    std::string tlsListen() { return "tls://127.0.0.1:" + std::to_string(testing::listenPort()); }

    std::unique_ptr<TestPki> pki_;
    std::string dir_;
};

// tls.md #5, #6: a FIFO hung the start in open() (SIGTERM could not stop it); now it is
// refused before it is opened, exit 2, naming the file and key.
TEST_F(TlsFiles, AFifoKeyIsAConfigErrorAtOnce) {
    const std::string fifo = dir_ + "/key.fifo";
    ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
    int status = 0;
    const auto start = std::chrono::steady_clock::now();
    const std::string out = runHandd(config("tls_cert = \"server.pem\"\ntls_key = \"key.fifo\"\n"),
                                     tlsListen(), status);
    EXPECT_EQ(status, 2) << out;
    EXPECT_LT(std::chrono::steady_clock::now() - start, 3s);
    EXPECT_NE(out.find(dir_ + "/h.toml: server.tls_key: " + fifo + ": not a regular file (a FIFO)"),
              std::string::npos)
        << out;
}

TEST_F(TlsFiles, ADirectoryCertificateIsNamedAsOne) {
    int status = 0;
    const std::string out =
        runHandd(config("tls_cert = \".\"\ntls_key = \"server.key\"\n"), tlsListen(), status);
    EXPECT_EQ(status, 2) << out;
    EXPECT_NE(out.find("h.toml: server.tls_cert: "), std::string::npos) << out;
    EXPECT_NE(out.find("not a regular file (a directory)"), std::string::npos) << out;
}

// tls.md #4: a 0644 key was served silently while a 0644 token was refused. 0640 (a group
// such as ssl-cert) is accepted.
TEST_F(TlsFiles, AKeyOthersMayReadIsRefusedAGroupReadableOneIsNot) {
    ::chmod(pki_->key.c_str(), 0644);
    int status = 0;
    std::string out = runHandd(config("tls_cert = \"server.pem\"\ntls_key = \"server.key\"\n"),
                               tlsListen(), status);
    EXPECT_EQ(status, 2) << out;
    EXPECT_NE(out.find("h.toml: server.tls_key: " + pki_->key + ": mode 0644 lets others read it"),
              std::string::npos)
        << out;
    ::chmod(pki_->key.c_str(), 0640);
    out = runHandd(config("tls_cert = \"server.pem\"\ntls_key = \"server.key\"\n"), tlsListen(),
                   status);
    EXPECT_EQ(status, 0) << out;
}

// tls.md #6: these exited 1 without naming the config file.
TEST_F(TlsFiles, TlsMistakesExitTwoNamingTheKey) {
    int status = 0;
    std::string out = runHandd(config("tls_cert = \"server.pem\"\n"), tlsListen(), status);
    EXPECT_EQ(status, 2) << out;
    EXPECT_NE(out.find("h.toml: server.tls_key: needed: a listen endpoint is tls://"),
              std::string::npos)
        << out;
    write("bad.pem", "not a certificate\n");
    out =
        runHandd(config("tls_cert = \"bad.pem\"\ntls_key = \"server.key\"\n"), tlsListen(), status);
    EXPECT_EQ(status, 2) << out;
    EXPECT_NE(out.find("h.toml: server.tls_cert: " + dir_ + "/bad.pem: no PEM certificate"),
              std::string::npos)
        << out;
    out = runHandd(config("tls_cert = \"server.pem\"\ntls_key = \"server.key\"\n"
                          "tls_client_ca = \"missing.pem\"\n"),
                   tlsListen(), status);
    EXPECT_EQ(status, 2) << out;
    EXPECT_NE(out.find("h.toml: server.tls_client_ca: " + dir_ + "/missing.pem"), std::string::npos)
        << out;
    // The key of another certificate.
    out = runHandd(config("tls_cert = \"server.pem\"\ntls_key = \"other-ca.key\"\n"), tlsListen(),
                   status);
    EXPECT_EQ(status, 2) << out;
    EXPECT_NE(out.find("h.toml: server.tls_key: " + dir_ +
                       "/other-ca.key: not the key of the certificate"),
              std::string::npos)
        << out;
}

// tls.md #9: tls_client_ca with only tcp:// ran without TLS and without a word.
TEST_F(TlsFiles, TlsKeysWithoutATlsListenerAreRefused) {
    int status = 0;
    const std::string out =
        runHandd(config("tls_client_ca = \"ca.pem\"\n"),
                 "tcp://127.0.0.1:" + std::to_string(testing::listenPort()), status);
    EXPECT_EQ(status, 2) << out;
    EXPECT_NE(out.find("h.toml: server.tls_client_ca: set, but no listen endpoint is tls://"),
              std::string::npos)
        << out;
}

// tls.md #9: an expired certificate loaded without a word; now a warning with its dates.
TEST_F(TlsFiles, AnExpiredCertificateIsWarnedOf) {
    TestPki::run("cd " + dir_ +
                 " && openssl req -new -key server.key -out old.csr -subj /CN=localhost 2>&1 && "
                 "openssl x509 -req -in old.csr -CA ca.pem -CAkey ca.key -CAcreateserial "
                 "-out old.pem -not_before 20200101000000Z -not_after 20210101000000Z 2>&1 || "
                 "openssl x509 -req -in old.csr -CA ca.pem -CAkey ca.key -CAcreateserial "
                 "-out old.pem -days -1 2>&1");
    int status = 0;
    const std::string out =
        runHandd(config("tls_cert = \"old.pem\"\ntls_key = \"server.key\"\n"), tlsListen(), status);
    EXPECT_EQ(status, 0) << out;
    EXPECT_NE(out.find("h.toml: server.tls_cert: " + dir_ + "/old.pem: the certificate expired on"),
              std::string::npos)
        << out;
    EXPECT_NE(out.find("(valid "), std::string::npos) << out;
}

// tls.md #2: a token rewritten in place and a certificate renewed in place were "nothing
// changed" on SIGHUP, and the revoked token kept control. Now both apply: the old token is
// refused at the next Control, the new one works, and new TLS connections get the new
// certificate (a client trusting only the new CA connects; one trusting the old does not).
TEST_F(TlsFiles, AReloadRotatesTheTokenAndRenewsTheCertificate) {
    const std::string token = write("auth.token", std::string(kToken) + "\n");
    const int port = testing::listenPort();
    const std::string tls = "tls://localhost:" + std::to_string(port);
    const std::string cfg = config("tls_cert = \"server.pem\"\ntls_key = \"server.key\"\n"
                                   "auth_token_file = \"auth.token\"\n");
    DaemonProcess d({"--config", cfg, "--listen", tls});
    const auto controlWith = [&](const std::string& t, const std::string& ca) {
        client::Client c;
        client::Options o;
        o.tls_ca_file = ca;
        o.auth_token = t;
        o.subscription.set_no_frames(true);
        try {
            c.connect(tls, o);
            v1::Control status;
            status.mutable_status();
            const auto reply = c.control(status);
            return reply.ok() ? std::string() : reply.message();
        } catch (const std::runtime_error& e) {
            return std::string(e.what());
        }
    };
    ASSERT_EQ(controlWith(kToken, pki_->ca), "") << d.log();
    // Rotated in place; the certificate replaced in place by one of the other CA.
    write("auth.token", std::string(kToken2) + "\n");
    TestPki::run("cd " + dir_ +
                 " && openssl req -new -key server.key -out new.csr -subj /CN=localhost 2>&1 && "
                 "openssl x509 -req -in new.csr -CA other-ca.pem -CAkey other-ca.key "
                 "-CAcreateserial -out new.pem -days 2 -extfile san.cnf 2>&1 && "
                 "cat new.pem > server.pem");
    ASSERT_EQ(kill(d.pid(), SIGHUP), 0);
    const auto until = std::chrono::steady_clock::now() + 10s;
    while (d.log().find("reload done") == std::string::npos &&
           d.log().find("reload failed") == std::string::npos &&
           std::chrono::steady_clock::now() < until)
        std::this_thread::sleep_for(50ms);
    const std::string log = d.log();
    EXPECT_NE(log.find("reload: server.auth_token_file: token changed, applied"), std::string::npos)
        << log;
    EXPECT_NE(log.find("reload: server.tls_cert: changed, for new connections, applied"),
              std::string::npos)
        << log;
    EXPECT_EQ(log.find("nothing changed"), std::string::npos) << log;
    EXPECT_EQ(log.find(kToken2), std::string::npos) << "a token in the log";
    EXPECT_NE(controlWith(kToken2, pki_->ca), "") << "the old certificate still served";
    EXPECT_EQ(controlWith(kToken2, pki_->other_ca), "") << d.log();
    EXPECT_NE(controlWith(kToken, pki_->other_ca).find("the auth token given is wrong"),
              std::string::npos)
        << "the revoked token still controls";
    // A bad token file fails the reload and keeps the running token.
    write("auth.token", "short\n");
    ASSERT_EQ(kill(d.pid(), SIGHUP), 0);
    while (d.log().find("reload failed") == std::string::npos &&
           std::chrono::steady_clock::now() < until + 10s)
        std::this_thread::sleep_for(50ms);
    EXPECT_NE(d.log().find("reload failed, the running configuration is kept: " + cfg +
                           ": server.auth_token_file: " + token),
              std::string::npos)
        << d.log();
    EXPECT_EQ(controlWith(kToken2, pki_->other_ca), "") << d.log();
}

// tls.md #9: over tls:// a client refused by a full budget saw the connection closed in the
// handshake; over tcp:// it is told Goodbye(SERVER_FULL) naming the budget. Now both.
TEST_F(TlsFiles, ATlsClientRefusedByAFullBudgetIsToldWhy) {
    const int port = testing::listenPort();
    const std::string tls = "tls://localhost:" + std::to_string(port);
    DaemonProcess d({"--config",
                     config("tls_cert = \"server.pem\"\ntls_key = \"server.key\"\n"
                            "max_tcp_clients = 1\n"),
                     "--listen", tls});
    client::Options o;
    o.tls_ca_file = pki_->ca;
    o.subscription.set_no_frames(true);
    client::Client first, second;
    first.connect(tls, o);
    std::string refused;
    try {
        second.connect(tls, o);
    } catch (const std::runtime_error& e) {
        refused = e.what();
    }
    EXPECT_NE(refused.find("server said goodbye"), std::string::npos) << refused;
    EXPECT_NE(refused.find("1 TCP clients"), std::string::npos) << refused << "\n" << d.log();
}

} // namespace
} // namespace handd
