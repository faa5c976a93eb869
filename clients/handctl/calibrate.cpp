// handctl calibrate: guide the user through the calibration poses, write the calibration file.
#include "clients/handctl/calibrate.hpp"

#include <array>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>

#include "config/calibration_file.hpp"

namespace handd::handctl {
namespace {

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

// Through a temporary file and a rename, so that a daemon never reads half a file.
void writeFile(const std::string& path, const v1::GloveCalibration& c, const std::string& notes) {
    const model::Calibration calibration = config::calibrationFromProto(c, "the daemon's reply");
    const std::filesystem::path p(path);
    if (p.has_parent_path())
        std::filesystem::create_directories(p.parent_path());
    const std::string tmp = path + ".tmp";
    {
        std::ofstream f(tmp, std::ios::trunc);
        f << config::formatCalibration(calibration, notes);
        if (!f.flush())
            throw std::runtime_error(tmp + ": cannot write");
    }
    std::filesystem::rename(tmp, path);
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
    writeFile(path, last, notes);
    out << "Wrote " << path << " (layout " << last.layout() << "). The daemon uses it now; "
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
    const v1::ControlReply reply = calibrate(c, args.token, *pose, args.hand);
    if (!reply.ok()) {
        err << "handctl: " << reply.message() << '\n';
        return 2;
    }
    out << reply.message() << '\n';
    if (!args.out.empty()) {
        writeFile(args.out, reply.calibration(),
                  "handd glove calibration, written by handctl calibrate --pose " + args.pose +
                      " on " + today());
        out << "Wrote " << args.out << '\n';
    }
    return 0;
}

} // namespace handd::handctl
