// The Unix socket's folder at start: one another user could replace the socket in is refused
// (exit 2, as a configuration error), a missing one is made 0750, the socket is 0660.
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "tests/integration/daemon_process.hpp"

using namespace handd::testing;

namespace {

struct Outcome {
    int exit_code = -1;
    std::string output;
};

// handd on the socket `path` alone for a second.
Outcome runOn(const std::string& path) {
    int status = 0;
    Outcome r;
    r.output = runCommand(std::string(HANDD_BIN) + " --listen unix:" + path + " --duration 1 2>&1",
                          status);
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return r;
}

std::string freshDir(const std::string& name, mode_t mode) {
    const std::string dir =
        ::testing::TempDir() + "handd-folder-" + std::to_string(getpid()) + "-" + name;
    std::filesystem::remove_all(dir);
    std::filesystem::create_directory(dir);
    chmod(dir.c_str(), mode);
    return dir;
}

} // namespace

TEST(SocketFolder, AFolderOthersMayWriteToWithoutTheStickyBitIsRefused) {
    const std::string dir = freshDir("open", 0777);
    const Outcome r = runOn(dir + "/h.sock");
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find("its folder " + dir +
                            " is writable by everyone without the sticky "
                            "bit"),
              std::string::npos)
        << r.output;
    EXPECT_FALSE(std::filesystem::exists(dir + "/h.sock"));
    const std::string group = freshDir("group", 0770);
    const Outcome g = runOn(group + "/h.sock");
    EXPECT_EQ(g.exit_code, 2) << g.output;
    EXPECT_NE(g.output.find("is writable by its group"), std::string::npos) << g.output;
    std::filesystem::remove_all(dir);
    std::filesystem::remove_all(group);
}

// The audit's case: another user made the folder first (in a sticky /tmp-like place).
TEST(SocketFolder, AFolderOfAnotherUserIsRefused) {
    if (geteuid() != 0)
        GTEST_SKIP() << "needs root to give the folder to another uid";
    const std::string dir = freshDir("theirs", 0755);
    ASSERT_EQ(chown(dir.c_str(), 65534, 65534), 0);
    const Outcome r = runOn(dir + "/h.sock");
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find("its folder " + dir + " is owned by uid 65534, neither the daemon's"),
              std::string::npos)
        << r.output;
    std::filesystem::remove_all(dir);
}

// A sticky folder others may write to is fine (/tmp); a missing one is made for the daemon
// and its group, and the socket is the daemon's and its group's whatever the umask.
TEST(SocketFolder, AMissingFolderIsMadeAndTheSocketModeIsSet) {
    const std::string sticky = freshDir("sticky", 01777);
    const std::string dir = sticky + "/made";
    const std::string path = dir + "/h.sock";
    const mode_t old = umask(0);
    DaemonProcess d({"--listen", "unix:" + path});
    umask(old);
    struct stat folder {
    }, sock{};
    ASSERT_EQ(stat(dir.c_str(), &folder), 0);
    EXPECT_EQ(folder.st_mode & 07777, 0750u);
    ASSERT_EQ(stat(path.c_str(), &sock), 0);
    EXPECT_TRUE(S_ISSOCK(sock.st_mode));
    EXPECT_EQ(sock.st_mode & 07777, 0660u);
    d.terminate(SIGTERM);
    std::filesystem::remove_all(sticky);
}
