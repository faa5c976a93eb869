// Reading what a real handd run published (--record-frames) and measuring it like the paper.
#include "tests/integration/frame_analysis.hpp"

#include <cstdlib>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include <sys/wait.h>

#include "wire/framing.hpp"

namespace handd::testing {

namespace {

struct Q {
    double w, x, y, z;
};

Q product(Q a, Q b) {
    return {a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z,
            a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
            a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x,
            a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w};
}

Q conj(Q q) {
    return {q.w, -q.x, -q.y, -q.z};
}

Q of(const v1::Quat& q) {
    return {q.w(), q.x(), q.y(), q.z()};
}

V3 rotate(Q q, V3 v) {
    const Q r = product(product(q, {0.0, v.x, v.y, v.z}), conj(q));
    return {r.x, r.y, r.z};
}

} // namespace

V3 turned(const v1::Quat& from, const v1::Quat& to) {
    Q d = product(of(to), conj(of(from)));
    if (d.w < 0.0)
        d = {-d.w, -d.x, -d.y, -d.z};
    const V3 axis{d.x, d.y, d.z};
    const double s = norm(axis);
    if (s < 1e-15)
        return 2.0 * axis;
    return (2.0 * std::atan2(s, d.w) / s) * axis;
}

V3 rotated(const v1::Quat& q, V3 v) {
    return rotate(of(q), v);
}

V3 inFrame(const v1::Pose& pose, V3 world_point) {
    return rotate(conj(of(pose.orientation())), world_point - of(pose.position()));
}

std::vector<v1::Frame> readFrames(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in)
        throw std::runtime_error("cannot read " + path);
    std::vector<v1::Frame> frames;
    std::string bytes;
    while (wire::readDelimited(in, 1 << 24, bytes) == wire::StreamStatus::Message) {
        v1::Frame f;
        if (!f.ParseFromString(bytes))
            throw std::runtime_error(path + ": a frame does not parse");
        frames.push_back(std::move(f));
    }
    return frames;
}

v1::Frame withoutCorrectedPosture(v1::Frame frame) {
    frame.clear_corrected();
    frame.clear_openxr_joints();
    for (auto& s : *frame.mutable_sensors())
        s.clear_displayed_centre();
    for (auto& hand : *frame.mutable_hands()) {
        hand.clear_corrected();
        hand.clear_openxr_joints();
        for (auto& s : *hand.mutable_sensors())
            s.clear_displayed_centre();
    }
    return frame;
}

v1::Frame withOpenXrJointsOfBefore(v1::Frame frame) {
    if (frame.openxr_joints_size() != 26 || frame.corrected().bones_size() != 20)
        return frame;
    const v1::Vec3& w = frame.corrected().world_from_wrist().position();
    const v1::Quat wrist_axes = frame.openxr_joints(1).pose().orientation();
    // XrHandJointEXT: the palm, then the index, middle, ring and little metacarpals (fingers
    // 1..4 of the frame's bones, 4 a finger, the knuckle first).
    const auto set = [&](int joint, double x, double y, double z) {
        v1::Pose* p = frame.mutable_openxr_joints(joint)->mutable_pose();
        p->mutable_position()->set_x(x);
        p->mutable_position()->set_y(y);
        p->mutable_position()->set_z(z);
        *p->mutable_orientation() = wrist_axes;
    };
    const v1::Vec3& middle = frame.corrected().bones(4 * 2).position();
    set(0, (w.x() + middle.x()) * 0.5, (w.y() + middle.y()) * 0.5, (w.z() + middle.z()) * 0.5);
    const int metacarpals[] = {6, 11, 16, 21};
    for (int f = 1; f <= 4; ++f) {
        const v1::Vec3& k = frame.corrected().bones(4 * f).position();
        set(metacarpals[f - 1], w.x() + (k.x() - w.x()) * 0.2, w.y() + (k.y() - w.y()) * 0.2,
            w.z() + (k.z() - w.z()) * 0.2);
    }
    return frame;
}

int runHandd(const std::string& args, const std::string& log) {
    const int status =
        std::system((std::string(HANDD_BIN) + " " + args + " >" + log + " 2>&1").c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string slurp(const std::string& path) {
    std::ifstream in(path);
    return std::string(std::istreambuf_iterator<char>(in), {});
}

bool touching(const v1::SensorFrame& s) {
    return s.state() == v1::SENSOR_STATE_CORRECTION || s.state() == v1::SENSOR_STATE_CONTACT;
}

std::vector<Window> grips(const std::vector<v1::Frame>& frames, int a, int b,
                          std::size_t min_frames) {
    std::vector<Window> out;
    std::size_t start = 0;
    bool in = false;
    for (std::size_t k = 0; k <= frames.size(); ++k) {
        const bool both =
            k < frames.size() && touching(frames[k].sensors(a)) && touching(frames[k].sensors(b));
        if (both && !in)
            start = k;
        if (!both && in && k - start >= min_frames)
            out.push_back({start, k});
        in = both;
    }
    return out;
}

V3 noSlipRolled(const std::vector<v1::Frame>& frames, Window w, int a, int b) {
    V3 rolled;
    for (std::size_t k = w.begin + 1; k < w.end; ++k) {
        const v1::SensorFrame& a0 = frames[k - 1].sensors(a);
        const v1::SensorFrame& b0 = frames[k - 1].sensors(b);
        const v1::SensorFrame& a1 = frames[k].sensors(a);
        const v1::SensorFrame& b1 = frames[k].sensors(b);
        const auto along = [](V3 d, V3 n) { return d - dot(d, n) * n; };
        const V3 axis = unit(of(a0.measured_centre()) - of(b0.measured_centre()));
        const V3 rel = along(of(a1.measured_centre()) - of(a0.measured_centre()), of(a0.normal())) -
                       along(of(b1.measured_centre()) - of(b0.measured_centre()), of(b0.normal()));
        rolled = rolled + 0.5 * cross(axis, rel);
    }
    return rolled;
}

} // namespace handd::testing
