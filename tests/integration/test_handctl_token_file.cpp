// handctl --token-file reads its file by the clients' one rule (the library's, as
// --read-token-file): blanks around the line removed, an empty first line refused as such,
// not sent as no token and then reported by the daemon as a missing read or auth token.
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "tests/integration/daemon_process.hpp"

namespace handd::testing {
namespace {

constexpr const char* kToken = "0123456789abcdef0123456789abcdef";

class HandctlTokenFile : public ::testing::Test {
protected:
    void SetUp() override {
        char tmpl[] = "/tmp/handctl-token-XXXXXX";
        ASSERT_NE(::mkdtemp(tmpl), nullptr);
        dir_ = tmpl;
    }
    void TearDown() override { std::filesystem::remove_all(dir_); }
    std::string write(const std::string& name, const std::string& text) {
        const std::string path = dir_ + "/" + name;
        std::ofstream(path) << text;
        ::chmod(path.c_str(), 0600);
        return path;
    }
    int handctl(const std::string& args, std::string& out) {
        int status = 0;
        out = runCommand(std::string(HANDCTL_BIN) + " " + args + " 2>&1", status);
        return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    }
    std::string dir_;
};

TEST_F(HandctlTokenFile, BlanksAroundTheTokenAreRemovedAndAnEmptyLineIsRefused) {
    const std::string good = write("good.token", std::string(kToken) + "\n");
    DaemonProcess d({"--auth-token-file", good});
    const std::string tcp = "--connect tcp://127.0.0.1:" + std::to_string(d.port());
    std::string out;
    // A leading blank, a tab and a CR after: the same token.
    const std::string lead = write("lead.token", std::string(" ") + kToken + "\t\r\n");
    EXPECT_EQ(handctl(tcp + " --token-file " + lead + " status", out), 0) << out;
    EXPECT_NE(out.find("daemon "), std::string::npos) << out;
    // An empty first line: said of the file, before anything is sent (usage error, 2).
    const std::string blank = write("blank.token", "\n" + std::string(kToken) + "\n");
    EXPECT_EQ(handctl(tcp + " --token-file " + blank + " status", out), 2) << out;
    EXPECT_EQ(out, "handctl: " + blank + ": the first line is empty, not a token\n");
    const std::string spaces = write("spaces.token", "  \n");
    EXPECT_EQ(handctl(tcp + " --token-file " + spaces + " status", out), 2) << out;
    EXPECT_EQ(out, "handctl: " + spaces + ": the first line is empty, not a token\n");
    // --read-token-file: the same words for the same file.
    EXPECT_NE(
        handctl(tcp + " --token-file " + good + " --read-token-file " + blank + " status", out), 0)
        << out;
    EXPECT_NE(out.find(blank + ": the first line is empty, not a token"), std::string::npos) << out;
}

} // namespace
} // namespace handd::testing
