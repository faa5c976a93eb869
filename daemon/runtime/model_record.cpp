// Hand geometry, glove calibration and tracker placement as recording payloads, bit-exact, for
// faithful replay.
#include "daemon/runtime/model_record.hpp"

#include <bit>
#include <cstdint>

namespace handd::runtime {
namespace {

class Writer {
public:
    void u8(std::uint8_t v) { out_.push_back(static_cast<char>(v)); }
    void f64(double v) {
        const auto bits = std::bit_cast<std::uint64_t>(v);
        for (int i = 0; i < 8; ++i) {
            out_.push_back(static_cast<char>((bits >> (8 * i)) & 0xFF));
        }
    }
    void vec3(const model::Vec3& v) {
        f64(v.x);
        f64(v.y);
        f64(v.z);
    }
    void pose(const model::Pose& p) {
        vec3(p.position);
        f64(p.orientation.w);
        f64(p.orientation.x);
        f64(p.orientation.y);
        f64(p.orientation.z);
    }
    std::string take() { return std::move(out_); }

private:
    std::string out_;
};

// Reads what Writer wrote; every read past the end sets failed() and yields zero.
class Reader {
public:
    explicit Reader(std::string_view in)
        : in_(in) {}
    std::uint8_t u8() {
        if (pos_ + 1 > in_.size()) {
            failed_ = true;
            return 0;
        }
        return static_cast<std::uint8_t>(in_[pos_++]);
    }
    double f64() {
        if (pos_ + 8 > in_.size()) {
            failed_ = true;
            return 0.0;
        }
        std::uint64_t bits = 0;
        for (int i = 0; i < 8; ++i) {
            bits |= static_cast<std::uint64_t>(static_cast<std::uint8_t>(in_[pos_ + i])) << (8 * i);
        }
        pos_ += 8;
        return std::bit_cast<double>(bits);
    }
    model::Vec3 vec3() {
        const double x = f64();
        const double y = f64();
        return model::Vec3(x, y, f64());
    }
    model::Pose pose() {
        model::Pose p;
        p.position = vec3();
        const double w = f64();
        const double x = f64();
        const double y = f64();
        p.orientation = model::Quat(w, x, y, f64());
        return p;
    }
    bool done() const { return !failed_ && pos_ == in_.size(); }
    bool more() const { return !failed_ && pos_ < in_.size(); }

private:
    std::string_view in_;
    std::size_t pos_ = 0;
    bool failed_ = false;
};

} // namespace

std::string encodeHand(const model::HandGeometry& hand) {
    Writer w;
    for (const model::FingerGeometry& f : hand.fingers) {
        w.pose(f.wrist_from_base);
        for (double l : f.segment_length) {
            w.f64(l);
        }
        for (const model::JointLimit& l : f.limits) {
            w.f64(l.lower);
            w.f64(l.upper);
        }
        w.u8(f.lateral_opening ? 1 : 0);
    }
    w.pose(hand.tracker_from_wrist);
    w.u8(static_cast<std::uint8_t>(hand.sensor_count));
    for (int s = 0; s < hand.sensor_count; ++s) {
        const model::SensorSpec& spec = hand.sensors[static_cast<std::size_t>(s)];
        w.u8(static_cast<std::uint8_t>(spec.finger + 1)); // 0: palm
        w.u8(static_cast<std::uint8_t>(spec.segment));
        w.vec3(spec.wrist_position);
        w.f64(spec.radius);
    }
    // Appended last, so recordings made before hands had a side (right) still decode.
    w.u8(static_cast<std::uint8_t>(hand.side));
    return w.take();
}

bool decodeHand(std::string_view payload, model::HandGeometry& out) {
    Reader r(payload);
    model::HandGeometry hand;
    for (model::FingerGeometry& f : hand.fingers) {
        f.wrist_from_base = r.pose();
        for (double& l : f.segment_length) {
            l = r.f64();
        }
        for (model::JointLimit& l : f.limits) {
            l.lower = r.f64();
            l.upper = r.f64();
        }
        f.lateral_opening = r.u8() != 0;
    }
    hand.tracker_from_wrist = r.pose();
    hand.sensor_count = r.u8();
    if (hand.sensor_count > model::kMaxSensors) {
        return false;
    }
    for (int s = 0; s < hand.sensor_count; ++s) {
        model::SensorSpec& spec = hand.sensors[static_cast<std::size_t>(s)];
        spec.finger = static_cast<int>(r.u8()) - 1;
        spec.segment = r.u8();
        spec.wrist_position = r.vec3();
        spec.radius = r.f64();
        if (spec.finger >= model::kFingers || spec.segment >= model::kSegmentsPerFinger) {
            return false;
        }
    }
    if (r.more()) {
        const std::uint8_t side = r.u8();
        if (side > static_cast<std::uint8_t>(model::Side::Left)) {
            return false;
        }
        hand.side = static_cast<model::Side>(side);
    }
    if (!r.done()) {
        return false;
    }
    out = hand;
    return true;
}

std::string encodeCalibration(const model::Calibration& c) {
    Writer w;
    w.u8(static_cast<std::uint8_t>(c.layout));
    for (std::size_t i = 0; i < c.gain.size(); ++i) {
        w.f64(c.gain[i]);
        w.f64(c.offset[i]);
    }
    w.f64(c.dip_from_pip);
    return w.take();
}

bool decodeCalibration(std::string_view payload, model::Calibration& out) {
    Reader r(payload);
    model::Calibration c;
    const std::uint8_t layout = r.u8();
    if (layout > static_cast<std::uint8_t>(model::GloveLayout::FiveDT14)) {
        return false;
    }
    c.layout = static_cast<model::GloveLayout>(layout);
    for (std::size_t i = 0; i < c.gain.size(); ++i) {
        c.gain[i] = r.f64();
        c.offset[i] = r.f64();
    }
    c.dip_from_pip = r.f64();
    if (!r.done()) {
        return false;
    }
    out = c;
    return true;
}

std::string encodePlacement(const TrackerPlacement& p) {
    Writer w;
    w.pose(p.world_from_transmitter);
    w.f64(p.metres_per_unit);
    w.u8(p.hemisphere ? 1 : 0);
    w.vec3(p.hemisphere.value_or(model::Vec3(0.0)));
    return w.take();
}

bool decodePlacement(std::string_view payload, TrackerPlacement& out) {
    Reader r(payload);
    TrackerPlacement p;
    p.world_from_transmitter = r.pose();
    p.metres_per_unit = r.f64();
    const bool has_hemisphere = r.u8() == 1;
    const model::Vec3 axis = r.vec3();
    if (!r.done())
        return false;
    if (has_hemisphere)
        p.hemisphere = axis;
    out = p;
    return true;
}

} // namespace handd::runtime
