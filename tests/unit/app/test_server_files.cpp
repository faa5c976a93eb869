// The [server] files (tls.md #2, #4-#6, #9): TLS files read through os::RegularFile and named
// by config file and key, the key's mode, TLS keys without a tls:// listener, and a reload's
// plan that finds a token or a certificate rewritten in place.
// links: handd_app handd_config handd_server
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include "config/config_error.hpp"
#include "daemon/app/reload.hpp"
#include "daemon/app/server_files.hpp"

using namespace handd;

namespace {

class ServerFiles : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        dir_ = ::testing::TempDir() + "server_files";
        std::filesystem::create_directories(dir_);
        const std::string ec = " -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes ";
        const std::string cmd = "cd " + dir_ + " && openssl req -x509" + ec +
                                "-keyout a.key -out a.pem -days 2 -subj /CN=a >/dev/null 2>&1 && "
                                "openssl req -x509" +
                                ec + "-keyout b.key -out b.pem -days 2 -subj /CN=b >/dev/null 2>&1";
        ASSERT_EQ(std::system(cmd.c_str()), 0);
    }
    static std::string path(const std::string& name) { return dir_ + "/" + name; }
    static app::Options tlsOptions(const std::string& cert, const std::string& key) {
        app::Options o;
        o.config_file = "h.toml";
        o.server.tls_cert_file = path(cert);
        o.server.tls_key_file = path(key);
        return o;
    }
    static std::string errorOf(const app::Options& o, const std::vector<wire::Endpoint>& listen) {
        try {
            app::loadTls(o, listen);
        } catch (const config::ConfigError& e) {
            return e.what();
        }
        return "";
    }
    static std::vector<wire::Endpoint> tls() {
        return {wire::Endpoint::parse("tls://127.0.0.1:1")};
    }
    static inline std::string dir_;
};

TEST_F(ServerFiles, LoadsAGoodPair) {
    EXPECT_NE(app::loadTls(tlsOptions("a.pem", "a.key"), tls()), nullptr);
    EXPECT_EQ(app::loadTls(app::Options{}, {wire::Endpoint::parse("tcp://127.0.0.1:1")}), nullptr);
}

TEST_F(ServerFiles, AFifoOrADirectoryIsRefusedByName) {
    const std::string fifo = path("k.fifo");
    unlink(fifo.c_str());
    ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
    EXPECT_EQ(errorOf(tlsOptions("a.pem", "k.fifo"), tls()),
              "h.toml: server.tls_key: " + fifo + ": not a regular file (a FIFO)");
    app::Options dir = tlsOptions("a.pem", "a.key");
    dir.server.tls_cert_file = dir_;
    EXPECT_EQ(errorOf(dir, tls()),
              "h.toml: server.tls_cert: " + dir_ + ": not a regular file (a directory)");
}

TEST_F(ServerFiles, TheKeysModeKeepsItFromOthers) {
    ::chmod(path("b.key").c_str(), 0644);
    const std::string e = errorOf(tlsOptions("b.pem", "b.key"), tls());
    EXPECT_EQ(
        e.rfind("h.toml: server.tls_key: " + path("b.key") + ": mode 0644 lets others read it", 0),
        0u)
        << e;
    ::chmod(path("b.key").c_str(), 0660);
    EXPECT_NE(errorOf(tlsOptions("b.pem", "b.key"), tls()).find("lets its group write it"),
              std::string::npos);
    ::chmod(path("b.key").c_str(), 0640); // a group such as ssl-cert: allowed
    EXPECT_EQ(errorOf(tlsOptions("b.pem", "b.key"), tls()), "");
    ::chmod(path("b.key").c_str(), 0600);
}

TEST_F(ServerFiles, BadPemAndMismatchedKeyNameTheirKey) {
    std::ofstream(path("junk.pem")) << "junk\n";
    EXPECT_EQ(
        errorOf(tlsOptions("junk.pem", "a.key"), tls())
            .rfind("h.toml: server.tls_cert: " + path("junk.pem") + ": no PEM certificate", 0),
        0u);
    EXPECT_EQ(
        errorOf(tlsOptions("a.pem", "b.key"), tls())
            .rfind("h.toml: server.tls_key: " + path("b.key") + ": not the key of the certificate",
                   0),
        0u);
    app::Options ca = tlsOptions("a.pem", "a.key");
    ca.server.tls_client_ca_file = path("none.pem");
    EXPECT_EQ(errorOf(ca, tls()).rfind("h.toml: server.tls_client_ca: " + path("none.pem"), 0), 0u);
}

TEST_F(ServerFiles, TlsKeysNeedATlsListenerAndItNeedsThem) {
    app::Options o;
    o.config_file = "h.toml";
    o.server.tls_client_ca_file = path("a.pem");
    EXPECT_EQ(errorOf(o, {wire::Endpoint::parse("tcp://127.0.0.1:1")})
                  .rfind("h.toml: server.tls_client_ca: set, but no listen endpoint is tls://", 0),
              0u);
    EXPECT_EQ(errorOf(app::Options{}, tls()).rfind("server.tls_cert: needed", 0), 0u);
}

// tls.md #2: only the names were compared, so a rewrite in place was "nothing changed".
TEST_F(ServerFiles, AReloadFindsATokenAndACertificateRewrittenInPlace) {
    const std::string token = path("auth.token");
    std::ofstream(token) << "0123456789abcdef0123456789abcdef\n";
    ::chmod(token.c_str(), 0600);
    app::Options running = tlsOptions("live.pem", "live.key");
    std::filesystem::copy_file(path("a.pem"), path("live.pem"),
                               std::filesystem::copy_options::overwrite_existing);
    std::filesystem::copy_file(path("a.key"), path("live.key"),
                               std::filesystem::copy_options::overwrite_existing);
    running.auth_token_file = token;
    app::loadServerFiles(running, tls());
    const app::Options fresh = running;
    EXPECT_FALSE(app::planReload(running, fresh).server_files.any());
    std::ofstream(token) << "fedcba9876543210fedcba9876543210\n";
    std::filesystem::copy_file(path("b.pem"), path("live.pem"),
                               std::filesystem::copy_options::overwrite_existing);
    std::filesystem::copy_file(path("b.key"), path("live.key"),
                               std::filesystem::copy_options::overwrite_existing);
    const app::ReloadPlan plan = app::planReload(running, fresh);
    EXPECT_EQ(plan.server_files.auth_token, "fedcba9876543210fedcba9876543210");
    EXPECT_NE(plan.server_files.tls, nullptr);
    EXPECT_EQ(plan.applied, (std::vector<std::string>{
                                "server.auth_token_file: token changed",
                                "server.tls_cert, server.tls_key: changed, for new connections"}));
    EXPECT_TRUE(plan.restart_only.empty());
    // A bad one fails the whole reload.
    std::ofstream(token) << "short\n";
    EXPECT_THROW(app::planReload(running, fresh), config::ConfigError);
}

} // namespace
