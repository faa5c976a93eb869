// handctl calibrate: guide the user through the calibration poses, write the calibration file.
#include "clients/handctl/calibrate.hpp"

#include <array>
#include <cerrno>
#include <climits>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <optional>
#include <stdexcept>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "config/calibration_file.hpp"
#include "os/regular_file.hpp"

namespace handd::handctl {
namespace {

// --out cannot take the calibration file: the message names the path (and its link's target).
class OutFileError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

struct Pose {
    const char* name; // as --pose takes it
    v1::CalibrationPose pose;
    const char* instruction;
};

// The order of the guide; docs/configuration.md, "Calibrating a glove", has the angles of each.
constexpr std::array<Pose, 3> kGuide{{
    {"flat", v1::CALIBRATION_POSE_FLAT,
     "flat hand: lay the hand flat on the table, fingers straight and together, the thumb "
     "alongside the index finger"},
    {"fist", v1::CALIBRATION_POSE_FIST,
     "fist: close the hand into a firm fist, the thumb over the middle of the index and middle "
     "fingers"},
    {"thumb-out", v1::CALIBRATION_POSE_THUMB_OUT,
     "thumb out: hand flat again, spread the thumb away from the index finger as far as it "
     "goes"},
}};

std::optional<v1::CalibrationPose> poseByName(const std::string& name) {
    for (const Pose& p : kGuide)
        if (name == p.name)
            return p.pose;
    if (name == "defaults")
        return v1::CALIBRATION_POSE_DEFAULTS;
    return std::nullopt;
}

v1::ControlReply calibrate(client::Client& c, const std::string& token, v1::CalibrationPose pose,
                           unsigned hand) {
    v1::Control control;
    control.set_auth_token(token);
    control.mutable_calibrate()->set_pose(pose);
    control.mutable_calibrate()->set_hand(hand);
    return c.control(control);
}

std::string reading(const v1::GloveCalibration& c) {
    std::string out;
    for (double v : c.reading())
        out += (out.empty() ? "" : " ") + std::to_string(static_cast<long long>(v));
    return out;
}

// What the path names once its symbolic links are followed (a relative target is read from
// the link's folder); the link itself is never replaced, so a calibration kept behind one (a
// link into a shared folder, as for a config) is updated where it lives. The target need not
// exist yet.
std::string followLinks(const std::string& path) {
    std::string p = path;
    for (int hops = 0; hops < 40; ++hops) { // Linux's own limit (ELOOP)
        struct stat st {};
        if (::lstat(p.c_str(), &st) != 0 || !S_ISLNK(st.st_mode))
            return p;
        std::string target(PATH_MAX, '\0');
        const ssize_t n = ::readlink(p.c_str(), target.data(), target.size());
        if (n < 0)
            throw OutFileError(path + ": cannot read the symbolic link: " + std::strerror(errno));
        target.resize(static_cast<std::size_t>(n));
        const auto slash = p.rfind('/');
        p = (!target.empty() && target.front() == '/') || slash == std::string::npos
                ? target
                : p.substr(0, slash + 1) + target;
    }
    throw OutFileError(path + ": too many levels of symbolic links");
}

// "PATH" or "PATH (-> TARGET)": the path as given, and where it leads when that differs.
std::string named(const std::string& path, const std::string& target) {
    return target == path ? path : path + " (-> " + target + ")";
}

// The calibration file is a regular file, as the daemon reads it (docs/configuration.md, "File
// limits"): what the path names must be one, or nothing yet. A device, a FIFO or a socket is
// never opened nor replaced (a rename over /dev/full would put a file in its place), and a
// folder is refused before anything is written beside it.
void checkTarget(const std::string& path, const std::string& target) {
    struct stat st {};
    if (::stat(target.c_str(), &st) == 0) {
        if (!S_ISREG(st.st_mode))
            throw OutFileError(named(path, target) + ": not a regular file (" +
                               std::string(os::fileTypeName(st.st_mode)) + ")");
    } else if (errno != ENOENT) {
        throw OutFileError(named(path, target) + ": " + std::strerror(errno));
    }
}

// Writes `text` to a new file beside `target` and renames it over `target`, so that a daemon
// never reads half a file and the old one stays whole when anything fails (the new file is
// removed then). The new file is created exclusively (O_EXCL: never through a link planted
// under its name) and keeps the permissions of the file it replaces.
void replaceFile(const std::string& path, const std::string& target, const std::string& text) {
    const std::filesystem::path parent = std::filesystem::path(target).parent_path();
    if (!parent.empty()) {
        std::error_code ec;
        std::filesystem::create_directories(parent, ec);
        if (ec)
            throw OutFileError(named(path, target) + ": cannot create the folder " +
                               parent.string() + ": " + ec.message());
    }
    struct stat old {};
    const bool replacing = ::stat(target.c_str(), &old) == 0;
    std::string tmp;
    int fd = -1;
    for (int i = 0; fd < 0 && i < 100; ++i) {
        tmp = target + ".tmp" +
              (i == 0 ? "" : "." + std::to_string(::getpid()) + "." + std::to_string(i));
        fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
        if (fd < 0 && errno != EEXIST)
            throw OutFileError(named(path, target) + ": cannot create " + tmp + ": " +
                               std::strerror(errno));
    }
    if (fd < 0)
        throw OutFileError(named(path, target) + ": cannot create " + tmp + ": " +
                           std::strerror(EEXIST));
    auto fail = [&](const std::string& what) {
        const std::string reason = std::strerror(errno);
        if (fd >= 0)
            ::close(fd);
        ::unlink(tmp.c_str());
        throw OutFileError(named(path, target) + ": " + what + ": " + reason);
    };
    if (replacing && ::fchmod(fd, old.st_mode & 07777) != 0)
        fail("cannot set the mode of " + tmp);
    for (std::size_t done = 0; done < text.size();) {
        const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
        if (n < 0 && errno == EINTR)
            continue;
        if (n <= 0)
            fail("cannot write " + tmp);
        done += static_cast<std::size_t>(n);
    }
    if (::fsync(fd) != 0)
        fail("cannot write " + tmp);
    const int closed = ::close(fd);
    fd = -1;
    if (closed != 0)
        fail("cannot write " + tmp);
    // Checked again: what the path names may have changed while the daemon answered.
    try {
        checkTarget(path, target);
    } catch (const OutFileError&) {
        ::unlink(tmp.c_str());
        throw;
    }
    if (::rename(tmp.c_str(), target.c_str()) != 0)
        fail("cannot replace it");
}

// The file written, as named() words it.
std::string writeFile(const std::string& path, const v1::GloveCalibration& c,
                      const std::string& notes) {
    const model::Calibration calibration = config::calibrationFromProto(c, "the daemon's reply");
    const std::string target = followLinks(path);
    checkTarget(path, target);
    replaceFile(path, target, config::formatCalibration(calibration, notes));
    return named(path, target);
}

// Before the daemon is asked anything: a path that cannot take the file is refused while
// nothing has been applied nor posed for.
bool outUsable(const std::string& path, std::ostream& err) {
    try {
        checkTarget(path, followLinks(path));
        return true;
    } catch (const OutFileError& e) {
        err << "handctl: --out " << e.what() << '\n';
        return false;
    }
}

std::string today() {
    const std::time_t now = std::time(nullptr);
    char text[32];
    std::strftime(text, sizeof text, "%Y-%m-%d %H:%M", std::localtime(&now));
    return text;
}

// One pose of the guide: asked again after a refusal until it is taken or skipped.
// nullopt: the user quit (or the input ended).
std::optional<bool> guideStep(client::Client& c, const CalibrateArgs& args, const Pose& pose,
                              std::size_t index, std::istream& in, std::ostream& out,
                              v1::GloveCalibration& last, std::string& notes) {
    out << index + 1 << "/" << kGuide.size() << " " << pose.instruction << ".\n";
    for (;;) {
        out << "   Hold it and press Enter (s Enter: skip, q Enter: quit) " << std::flush;
        std::string line;
        if (!std::getline(in, line) || line == "q") {
            out << '\n';
            return std::nullopt;
        }
        if (line == "s")
            return false;
        const v1::ControlReply reply = calibrate(c, args.token, pose.pose, args.hand);
        if (!reply.ok()) {
            out << "   refused: " << reply.message() << '\n';
            continue;
        }
        out << "   " << reply.message() << '\n';
        last = reply.calibration();
        notes += std::string(pose.name) + " reading: " + reading(reply.calibration()) + "\n";
        return true;
    }
}

int guide(client::Client& c, const CalibrateArgs& args, std::istream& in, std::ostream& out,
          std::ostream& err) {
    const std::string path = args.out.empty() ? defaultCalibrationPath() : args.out;
    if (!outUsable(path, err))
        return 2;
    out << "Calibrating the daemon's glove; the file will be " << path << ".\n";
    v1::GloveCalibration last;
    std::string notes = "handd glove calibration, written by handctl calibrate on " + today() +
                        "\nangle = gain * raw + offset; the readings each pose was taken from:\n";
    bool any = false;
    for (std::size_t i = 0; i < kGuide.size(); ++i) {
        const auto taken = guideStep(c, args, kGuide[i], i, in, out, last, notes);
        if (!taken) {
            err << "handctl: calibration stopped; nothing written (the daemon keeps what it "
                   "applied until it restarts)\n";
            return 1;
        }
        any = any || *taken;
    }
    if (!any) {
        err << "handctl: every pose skipped; nothing written\n";
        return 1;
    }
    out << "Wrote " << writeFile(path, last, notes) << " (layout " << last.layout()
        << "). The daemon uses it now; "
        << "start it with --calibration " << path << " (or calibration = \"" << path
        << "\" in its config) to keep it.\n";
    return 0;
}

} // namespace

std::string defaultCalibrationPath() {
    if (const char* xdg = std::getenv("XDG_CONFIG_HOME"); xdg && *xdg)
        return std::string(xdg) + "/handd/calibration.toml";
    const char* home = std::getenv("HOME");
    return std::string(home && *home ? home : ".") + "/.config/handd/calibration.toml";
}

int runCalibrate(client::Client& c, const CalibrateArgs& args, std::istream& in, std::ostream& out,
                 std::ostream& err) {
    if (args.pose.empty())
        return guide(c, args, in, out, err);
    const auto pose = poseByName(args.pose);
    if (!pose) {
        err << "handctl: --pose: expected flat, fist, thumb-out or defaults, got \"" << args.pose
            << "\"\n";
        return 2;
    }
    if (!args.out.empty() && !outUsable(args.out, err))
        return 2;
    const v1::ControlReply reply = calibrate(c, args.token, *pose, args.hand);
    if (!reply.ok()) {
        err << "handctl: " << reply.message() << '\n';
        return 2;
    }
    out << reply.message() << '\n';
    if (!args.out.empty()) {
        out << "Wrote "
            << writeFile(args.out, reply.calibration(),
                         "handd glove calibration, written by handctl calibrate --pose " +
                             args.pose + " on " + today())
            << '\n';
    }
    return 0;
}

} // namespace handd::handctl
