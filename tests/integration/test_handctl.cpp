// handctl against the real daemon: status, parameters set and refused, the parameter list,
// a scene loaded from a file, and a bad file refused before anything is sent.
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>
#include <vector>

#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include "handd/client.hpp"
#include "tests/integration/daemon_process.hpp"

using handd::testing::DaemonProcess;
using handd::testing::runCommand;

namespace {

class HandctlTest : public ::testing::Test {
protected:
    static void SetUpTestSuite() { daemon_ = new DaemonProcess(); }
    static void TearDownTestSuite() {
        delete daemon_;
        daemon_ = nullptr;
    }
    // handctl over the daemon's Unix socket (same user: authorised), stderr with stdout.
    static std::string handctl(const std::string& args, int& status) {
        int raw = 0;
        std::string out = runCommand(
            std::string(HANDCTL_BIN) + " --connect " + daemon_->unix() + " " + args + " 2>&1", raw);
        status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
        return out;
    }
    static DaemonProcess* daemon_;
};

DaemonProcess* HandctlTest::daemon_ = nullptr;

std::string slurp(const std::string& path) {
    std::ifstream in(path);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
}

// The names in `dir`, sorted: what a write left beside its file.
std::vector<std::string> namesIn(const std::string& dir) {
    std::vector<std::string> names;
    for (const auto& e : std::filesystem::directory_iterator(dir))
        names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
}

// Each object's friction in the daemon's scene, by id, from its status.
std::map<int, double> frictions(const DaemonProcess& daemon) {
    handd::client::Options options;
    options.subscription.set_no_frames(true);
    handd::client::Client c;
    c.connect(daemon.unix(), options);
    handd::v1::Control status;
    status.mutable_status();
    const handd::v1::ControlReply reply = c.control(status);
    std::map<int, double> out;
    for (const auto& o : reply.status().scene().objects())
        out[o.id()] = o.mu_max();
    return out;
}

} // namespace

TEST_F(HandctlTest, StatusShowsDevicesLoopAndParameters) {
    int status = -1;
    std::string out;
    // The first figures come with the loop's first window (100 ms after start).
    for (int i = 0; i < 50; ++i) {
        out = handctl("status", status);
        if (out.find("not connected") == std::string::npos)
            break;
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    EXPECT_EQ(status, 0) << out;
    EXPECT_NE(out.find("glove   sim:roll-sphere connected"), std::string::npos) << out;
    EXPECT_NE(out.find("tracker sim:roll-sphere connected"), std::string::npos) << out;
    EXPECT_NE(out.find(" / 1000 Hz"), std::string::npos) << out;
    EXPECT_NE(out.find("mode=coupled"), std::string::npos) << out;
}

TEST_F(HandctlTest, SetChangesWhatStatusShowsAndRangesAreEnforced) {
    int status = -1;
    std::string out = handctl("set kr 0.25", status);
    EXPECT_EQ(status, 0) << out;
    EXPECT_NE(out.find("PARAMETER_KR set"), std::string::npos) << out;
    out = handctl("status", status);
    EXPECT_NE(out.find(" kr=0.25 "), std::string::npos) << out;

    out = handctl("set kr 1e9", status);
    EXPECT_EQ(status, 2);
    EXPECT_NE(out.find("kr: expected a number in [0, 100], got '1e9'"), std::string::npos) << out;
    out = handctl("set speed 3", status);
    EXPECT_EQ(status, 2);
    EXPECT_NE(out.find("unknown parameter 'speed' (known: mu_max, kt"), std::string::npos) << out;
    out = handctl("set weighting paper", status);
    EXPECT_EQ(status, 0) << out;
    out = handctl("status", status);
    EXPECT_NE(out.find(" weighting=paper "), std::string::npos) << out;
    handctl("set weighting inverse-square", status);
    handctl("set kr 1", status);
}

TEST_F(HandctlTest, FrictionOfOneObject) {
    int status = -1;
    std::string out = handctl("set mu_max 0.9 --object 2", status);
    EXPECT_EQ(status, 0) << out;
    out = handctl("--json status", status);
    // The box (id 2) has 0.9 now; the sphere keeps the scene's default.
    EXPECT_NE(out.find("\"id\":2,\"shape\":{\"kind\":\"SHAPE_KIND_BOX\""), std::string::npos);
    EXPECT_NE(out.find("\"muMax\":0.9"), std::string::npos) << out;
    out = handctl("set mu_max 0.9 --object 77", status);
    EXPECT_EQ(status, 2);
    EXPECT_NE(out.find("mu_max: no object with id 77"), std::string::npos) << out;
}

TEST_F(HandctlTest, ParamsListsTheTable) {
    int status = -1;
    const std::string out = handctl("params", status);
    EXPECT_EQ(status, 0);
    EXPECT_NE(out.find("| `tangency_tolerance` | 1e-05 m | a number in [1e-09, 0.001] m |"),
              std::string::npos)
        << out;
}

TEST_F(HandctlTest, SceneLoadFromAFileAndABadFileRefused) {
    const std::string scene = daemon_->dir() + "/three.toml";
    std::ofstream(scene) << "[[object]]\nid = 5\nshape = \"sphere\"\nradius = 0.02\n"
                            "position = [0, 0.2, 0]\n[[object]]\nid = 6\nshape = \"box\"\n"
                            "half_extents = [0.01, 0.01, 0.01]\nposition = [0.1, 0, 0]\n"
                            "[[object]]\nid = 7\nshape = \"cylinder\"\nradius = 0.01\n"
                            "half_height = 0.05\nposition = [0, 0, 0.3]\n";
    int status = -1;
    std::string out = handctl("scene load " + scene, status);
    EXPECT_EQ(status, 0) << out;
    EXPECT_NE(out.find("scene loaded: 3 objects"), std::string::npos) << out;

    const std::string bad = daemon_->dir() + "/bad.toml";
    std::ofstream(bad) << "[[object]]\nid = 5\nshape = \"sphere\"\nradius = -1\n"
                          "position = [0, 0.2, 0]\n";
    out = handctl("scene load " + bad, status);
    EXPECT_EQ(status, 2);
    EXPECT_NE(out.find(bad + ": object[0].radius: expected a positive number"), std::string::npos)
        << out;
    out = handctl("status", status);
    EXPECT_NE(out.find("daemon"), std::string::npos);
}

// --out names a device, a FIFO or a folder: refused before the daemon is asked, the node left
// as it was (a rename over it would have put a regular file in its place), nothing beside it.
TEST_F(HandctlTest, CalibrateOutRefusesWhatIsNotARegularFile) {
    const std::string dir = daemon_->dir() + "/out-nodes";
    std::filesystem::create_directory(dir);
    const std::string fifo = dir + "/fifo", folder = dir + "/folder", dev = dir + "/full";
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    std::filesystem::create_directory(folder);
    // /dev/full's numbers, in our own folder; only root may make it.
    const bool have_dev = ::mknod(dev.c_str(), S_IFCHR | 0600, makedev(1, 7)) == 0;
    struct Case {
        std::string path, type;
        unsigned mode;
    };
    std::vector<Case> cases{{fifo, "a FIFO", S_IFIFO}, {folder, "a directory", S_IFDIR}};
    if (have_dev)
        cases.push_back({dev, "a character device", S_IFCHR});
    const std::vector<std::string> before = namesIn(dir);
    for (const Case& c : cases) {
        int status = -1;
        const std::string out = handctl("calibrate --pose defaults --out " + c.path, status);
        EXPECT_EQ(status, 2) << out;
        EXPECT_NE(out.find("handctl: --out " + c.path + ": not a regular file (" + c.type + ")"),
                  std::string::npos)
            << out;
        EXPECT_EQ(out.find("calibration: layout"), std::string::npos) << "daemon asked: " << out;
        EXPECT_EQ(out.find("Wrote"), std::string::npos) << out;
        EXPECT_EQ(out.find("filesystem error"), std::string::npos) << out;
        struct stat st {};
        ASSERT_EQ(::lstat(c.path.c_str(), &st), 0) << c.path;
        EXPECT_EQ(st.st_mode & S_IFMT, c.mode) << c.path;
    }
    EXPECT_EQ(namesIn(dir), before);
    EXPECT_TRUE(std::filesystem::is_empty(folder));
}

// --out through a symlink: the file it names is replaced (keeping its mode), the link stays a
// link; a link to a folder is refused like the folder.
TEST_F(HandctlTest, CalibrateOutWritesThroughASymlink) {
    const std::string dir = daemon_->dir() + "/out-links";
    std::filesystem::create_directories(dir + "/keep");
    const std::string target = dir + "/keep/real.toml", link = dir + "/link.toml";
    std::ofstream(target) << "# mine\n";
    ASSERT_EQ(::chmod(target.c_str(), 0640), 0);
    std::filesystem::create_symlink("keep/real.toml", link); // relative: from the link's folder
    int status = -1;
    std::string out = handctl("calibrate --pose defaults --out " + link, status);
    ASSERT_EQ(status, 0) << out;
    EXPECT_NE(out.find("Wrote " + link + " (-> " + dir + "/keep/real.toml)"), std::string::npos)
        << out;
    EXPECT_TRUE(std::filesystem::is_symlink(link));
    EXPECT_EQ(std::filesystem::read_symlink(link), "keep/real.toml");
    const std::string text = slurp(target);
    EXPECT_EQ(text.rfind("# handd glove calibration, written by handctl calibrate --pose "
                         "defaults",
                         0),
              0u)
        << text;
    EXPECT_NE(text.find("layout = "), std::string::npos) << text;
    struct stat st {};
    ASSERT_EQ(::stat(target.c_str(), &st), 0);
    EXPECT_EQ(st.st_mode & 07777, 0640u);
    EXPECT_EQ(namesIn(dir + "/keep"), std::vector<std::string>{"real.toml"});

    // A dangling link: the file is made where it points.
    const std::string dangling = dir + "/dangling.toml";
    std::filesystem::create_symlink("keep/new.toml", dangling);
    out = handctl("calibrate --pose defaults --out " + dangling, status);
    EXPECT_EQ(status, 0) << out;
    EXPECT_TRUE(std::filesystem::is_symlink(dangling));
    EXPECT_TRUE(std::filesystem::is_regular_file(dir + "/keep/new.toml"));

    const std::string to_folder = dir + "/folder-link";
    std::filesystem::create_directory_symlink("keep", to_folder);
    out = handctl("calibrate --pose defaults --out " + to_folder, status);
    EXPECT_EQ(status, 2) << out;
    EXPECT_NE(
        out.find("--out " + to_folder + " (-> " + dir + "/keep): not a regular file (a directory)"),
        std::string::npos)
        << out;
    EXPECT_TRUE(std::filesystem::is_symlink(to_folder));
}

// Objects without mu_max get the daemon's running [model] mu_max, as the same file loaded by
// the daemon itself does (--scene, a reload); --default-mu overrides it; a bad --default-mu is
// the flag's fault, not the file's.
TEST(HandctlSceneFriction, ObjectsWithoutMuTakeTheDaemonsMuMax) {
    char tmpl[] = "/tmp/handctl-mu-XXXXXX";
    ASSERT_NE(::mkdtemp(tmpl), nullptr);
    const std::string dir = tmpl, config = dir + "/handd.toml", scene = dir + "/scene.toml";
    std::ofstream(config) << "[model]\nmu_max = 0.7\n";
    std::ofstream(scene) << "[[object]]\nid = 5\nshape = \"sphere\"\nradius = 0.02\n"
                            "position = [0, 0.3, 0]\n[[object]]\nid = 6\nshape = \"sphere\"\n"
                            "radius = 0.02\nposition = [0, 0.5, 0]\nmu_max = 0.2\n";
    DaemonProcess daemon({"--config", config});
    auto handctl = [&](const std::string& args, int& status) {
        int raw = 0;
        std::string out = runCommand(
            std::string(HANDCTL_BIN) + " --connect " + daemon.unix() + " " + args + " 2>&1", raw);
        status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
        return out;
    };
    int status = -1;
    std::string out = handctl("scene load " + scene, status);
    ASSERT_EQ(status, 0) << out;
    EXPECT_EQ(frictions(daemon), (std::map<int, double>{{5, 0.7}, {6, 0.2}}));

    // The running value, not the file's: after a set, a load takes the new one.
    out = handctl("set mu_max 0.9", status);
    ASSERT_EQ(status, 0) << out;
    out = handctl("scene load " + scene, status);
    ASSERT_EQ(status, 0) << out;
    EXPECT_EQ(frictions(daemon), (std::map<int, double>{{5, 0.9}, {6, 0.2}}));

    out = handctl("scene load " + scene + " --default-mu 0.3", status);
    ASSERT_EQ(status, 0) << out;
    EXPECT_EQ(frictions(daemon), (std::map<int, double>{{5, 0.3}, {6, 0.2}}));

    for (const std::string bad : {"200", "-1", "nan"}) {
        out = handctl("scene load " + scene + " --default-mu " + bad, status);
        EXPECT_EQ(status, 2) << out;
        EXPECT_EQ(out, "handctl: --default-mu: expected a number in [0, 100], got " + bad + "\n");
    }
    EXPECT_EQ(frictions(daemon), (std::map<int, double>{{5, 0.3}, {6, 0.2}}));
    std::filesystem::remove_all(dir);
}
