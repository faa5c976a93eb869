// The control and read token files: refused unless mode 0600 or stricter and at least 128 bits.
// links: handd_app handd_config
#include <fstream>

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include "config/config_error.hpp"
#include "daemon/app/token_file.hpp"

using namespace handd;

namespace {

std::string writeToken(const std::string& name, const std::string& text, mode_t mode) {
    const std::string path = ::testing::TempDir() + name;
    std::ofstream(path) << text;
    chmod(path.c_str(), mode);
    return path;
}

std::string errorOf(const std::string& path) {
    try {
        app::readTokenFile(path);
    } catch (const config::ConfigError& e) {
        return e.what();
    }
    return "";
}

} // namespace

TEST(TokenFile, AcceptedForms) {
    EXPECT_EQ(os::tokenStrengthProblem("0123456789abcdef0123456789ABCDEF"), ""); // 32 hex digits
    EXPECT_EQ(os::tokenStrengthProblem("q83vEjRWeJq83vEjRWeJqw=="), ""); // 22 base64 + padding
    EXPECT_EQ(os::tokenStrengthProblem("q83v-jRW_Jq83vEjRWeJqw"), "");   // base64url
    EXPECT_NE(os::tokenStrengthProblem("0123456789abcdef0123456789abcde"), ""); // 31 hex: 124 bits
    EXPECT_NE(os::tokenStrengthProblem("q83vEjRWeJq83vEjRWeJq"), "");           // 21 base64
    EXPECT_NE(os::tokenStrengthProblem("correct horse battery staple"), ""); // not an accepted form
    EXPECT_NE(os::tokenStrengthProblem(""), "");
}

TEST(TokenFile, ModeMustBe0600OrStricter) {
    const std::string token = "0123456789abcdef0123456789abcdef\n";
    EXPECT_EQ(errorOf(writeToken("tok600", token, 0600)), "");
    EXPECT_EQ(errorOf(writeToken("tok400", token, 0400)), "");
    const std::string e = errorOf(writeToken("tok644", token, 0644));
    EXPECT_NE(e.find("tok644: token file: mode 0644 lets its group and others read it"),
              std::string::npos)
        << e;
    // The group's bits are the group's (tls.md #7: 0640 was "lets others read it").
    const std::string g = errorOf(writeToken("tok640", token, 0640));
    EXPECT_NE(g.find("mode 0640 lets its group read it; expected 0600"), std::string::npos) << g;
    const std::string o = errorOf(writeToken("tok604", token, 0604));
    EXPECT_NE(o.find("mode 0604 lets others read it"), std::string::npos) << o;
}

TEST(TokenFile, WeakTokenNamesTheFile) {
    const std::string e = errorOf(writeToken("tokshort", "abc\n", 0600));
    EXPECT_NE(e.find("tokshort: token file:"), std::string::npos) << e;
    EXPECT_NE(e.find("128 bits"), std::string::npos) << e;
    EXPECT_EQ(app::readTokenFile(writeToken("tokcr", "0123456789abcdef0123456789abcdef\r\n", 0600)),
              "0123456789abcdef0123456789abcdef");
}

// Read through os::RegularFile: a FIFO of mode 0600 is refused without blocking, a token
// file past 4 KiB before it is read.
TEST(TokenFile, OnlyASmallRegularFile) {
    const std::string fifo = ::testing::TempDir() + "tokfifo";
    unlink(fifo.c_str());
    ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
    EXPECT_EQ(errorOf(fifo), fifo + ": not a regular file (a FIFO)");
    const std::string big = writeToken(
        "tokbig", "0123456789abcdef0123456789abcdef\n" + std::string(5000, '#') + "\n", 0600);
    EXPECT_NE(errorOf(big).find("more than the 4 KiB a token file may have"), std::string::npos)
        << errorOf(big);
}

// tls.md #7: the key that named the file is in every message, so a bad read_token_file is not
// taken for the auth_token_file (both files may be called `token`).
TEST(TokenFile, NamesTheKeyThatNamedIt) {
    const std::string path = writeToken("tokkey", "0123456789abcdef0123456789abcdef\n", 0644);
    std::string e;
    try {
        app::readTokenFile(path, "h.toml: server.read_token_file");
    } catch (const config::ConfigError& error) {
        e = error.what();
    }
    EXPECT_EQ(e.rfind("h.toml: server.read_token_file: " + path + ": mode 0644", 0), 0u) << e;
    EXPECT_EQ(e.find("auth"), std::string::npos) << e;
    const std::string fifo = ::testing::TempDir() + "tokkeyfifo";
    unlink(fifo.c_str());
    ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
    try {
        app::readTokenFile(fifo, "h.toml: server.auth_token_file");
        e.clear();
    } catch (const config::ConfigError& error) {
        e = error.what();
    }
    EXPECT_EQ(e, "h.toml: server.auth_token_file: " + fifo + ": not a regular file (a FIFO)");
}

TEST(TokenFile, PermissionWords) {
    EXPECT_EQ(os::permissionProblem(0100600, 077), "");
    EXPECT_EQ(os::permissionProblem(0100640, 077), "mode 0640 lets its group read it");
    EXPECT_EQ(os::permissionProblem(0100660, 077), "mode 0660 lets its group read and write it");
    EXPECT_EQ(os::permissionProblem(0100666, 077),
              "mode 0666 lets its group and others read and write it");
    EXPECT_EQ(os::permissionProblem(0100640, 027), "");
    EXPECT_EQ(os::permissionProblem(0100644, 027), "mode 0644 lets others read it");
}
