// The clients' token files: one rule for the line (blanks around it removed, an empty line
// refused, naming the file), and handd's rules for a token a server holds (handd-web's):
// mode 0600 or stricter, at least 128 bits, a regular file of at most 4 KiB.
// links: handd_client handd_web_core handd_os
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include "clients/web/core/secret_files.hpp"
#include "handd/client.hpp"
#include "os/secret_file.hpp"

namespace {

using handd::client::readTokenFile;
using handd::web::readSecretTokenFile;

constexpr const char* kHex = "0123456789abcdef0123456789abcdef";

class TokenFile : public ::testing::Test {
protected:
    void SetUp() override {
        char tmpl[] = "/tmp/handd-token-file-XXXXXX";
        ASSERT_NE(::mkdtemp(tmpl), nullptr);
        dir_ = tmpl;
    }
    void TearDown() override { std::filesystem::remove_all(dir_); }
    std::string write(const std::string& name, const std::string& text, mode_t mode = 0600) {
        const std::string path = dir_ + "/" + name;
        std::ofstream(path, std::ios::binary) << text;
        ::chmod(path.c_str(), mode);
        return path;
    }
    std::string dir_;
};

// What `read` threw, "" when it did not.
template <class Read> std::string refusal(Read read, const std::string& path) {
    try {
        (void)read(path);
        return "";
    } catch (const std::runtime_error& e) {
        return e.what();
    }
}

TEST_F(TokenFile, BlanksAroundTheLineAreRemovedAndAnEmptyLineIsRefused) {
    EXPECT_EQ(readTokenFile(write("lead", std::string(" ") + kHex + "\n")), kHex);
    EXPECT_EQ(readTokenFile(write("trail", std::string(kHex) + " \t\r\n")), kHex);
    EXPECT_EQ(readTokenFile(write("nonl", kHex)), kHex);
    const std::string blank = write("blank", "\n" + std::string(kHex) + "\n");
    EXPECT_EQ(refusal(readTokenFile, blank), blank + ": the first line is empty, not a token");
    const std::string spaces = write("spaces", "  \r\n");
    EXPECT_EQ(refusal(readTokenFile, spaces), spaces + ": the first line is empty, not a token");
    const std::string missing = dir_ + "/missing";
    EXPECT_EQ(refusal(readTokenFile, missing),
              missing + ": cannot read the token (its first line)");
}

TEST_F(TokenFile, ASecretIsReadByTheSameRule) {
    EXPECT_EQ(readSecretTokenFile(write("lead", std::string(" ") + kHex + "\r\n")), kHex);
    EXPECT_EQ(readSecretTokenFile(write("ro", std::string(kHex) + "\n", 0400)), kHex);
    const std::string blank = write("blank", "\n" + std::string(kHex) + "\n");
    EXPECT_EQ(refusal(readSecretTokenFile, blank),
              blank + ": the first line is empty, not a token");
    const std::string empty = write("empty", "");
    EXPECT_EQ(refusal(readSecretTokenFile, empty),
              empty + ": the first line is empty, not a token");
}

TEST_F(TokenFile, ASecretReadableByOthersOrItsGroupIsRefused) {
    const std::string world = write("world", std::string(kHex) + "\n", 0644);
    EXPECT_EQ(refusal(readSecretTokenFile, world),
              world + ": mode 0644 lets its group and others read it; expected 0600 or stricter "
                      "(chmod 600)");
    const std::string group = write("group", std::string(kHex) + "\n", 0640);
    EXPECT_EQ(refusal(readSecretTokenFile, group),
              group + ": mode 0640 lets its group read it; expected 0600 or stricter (chmod 600)");
    const std::string writable = write("gw", std::string(kHex) + "\n", 0620);
    EXPECT_NE(refusal(readSecretTokenFile, writable).find("lets its group write it"),
              std::string::npos);
}

TEST_F(TokenFile, ASecretOfFewerThan128BitsIsRefused) {
    const std::string word = write("word", "password\n");
    EXPECT_EQ(refusal(readSecretTokenFile, word),
              word + ": a base64 token needs at least 22 characters (128 bits)");
    const std::string hex = write("hex", "0123456789abcdef\n");
    EXPECT_EQ(refusal(readSecretTokenFile, hex),
              hex + ": a hex token needs at least 32 digits (128 bits)");
    const std::string spaced = write("spaced", "correct horse battery staple\n");
    EXPECT_NE(refusal(readSecretTokenFile, spaced).find("expected at least 32 hex digits"),
              std::string::npos);
    // base64url of 16 bytes, with and without its padding.
    EXPECT_EQ(readSecretTokenFile(write("b64", "q83vEjRWeJCrze8SNFZ4kA==\n")),
              "q83vEjRWeJCrze8SNFZ4kA==");
    EXPECT_EQ(readSecretTokenFile(write("b64url", "viewer-7f3a9c1e5b2d4086_1c3\n")),
              "viewer-7f3a9c1e5b2d4086_1c3");
}

TEST_F(TokenFile, ASecretMustBeASmallRegularFile) {
    const std::string big = write("big", std::string(kHex) + "\n" + std::string(5000, 'x'));
    EXPECT_NE(
        refusal(readSecretTokenFile, big).find("bytes, more than the 4 KiB a token file may have"),
        std::string::npos);
    EXPECT_EQ(refusal(readSecretTokenFile, dir_), dir_ + ": not a regular file (a directory)");
    // A FIFO is refused at once, not waited on for a writer.
    const std::string fifo = dir_ + "/fifo";
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    EXPECT_EQ(refusal(readSecretTokenFile, fifo), fifo + ": not a regular file (a FIFO)");
    const std::string missing = dir_ + "/missing";
    EXPECT_EQ(refusal(readSecretTokenFile, missing),
              missing + ": cannot open the token file: No such file or directory");
}

TEST(PrivateMode, SaysWhoMayDoWhat) {
    using handd::os::permissionProblem;
    EXPECT_EQ(permissionProblem(S_IFREG | 0600, 077), "");
    EXPECT_EQ(permissionProblem(S_IFREG | 0640, 027), "");
    EXPECT_EQ(permissionProblem(S_IFREG | 0644, 027), "mode 0644 lets others read it");
    EXPECT_EQ(permissionProblem(S_IFREG | 0660, 027), "mode 0660 lets its group write it");
    EXPECT_EQ(permissionProblem(S_IFREG | 0602, 077), "mode 0602 lets others write it");
}

} // namespace
