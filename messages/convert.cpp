// Conversions between model value types and their v1 messages.
#include "messages/convert.hpp"

#include <cmath>

#include "model/bounds.hpp"

namespace handd::messages {

void toProto(const model::Vec3& v, v1::Vec3& out) {
    out.set_x(v.x);
    out.set_y(v.y);
    out.set_z(v.z);
}

void toProto(const model::Quat& q, v1::Quat& out) {
    out.set_w(q.w);
    out.set_x(q.x);
    out.set_y(q.y);
    out.set_z(q.z);
}

void toProto(const model::Pose& p, v1::Pose& out) {
    toProto(p.position, *out.mutable_position());
    toProto(p.orientation, *out.mutable_orientation());
}

v1::ShapeKind toProto(model::ShapeKind k) {
    switch (k) {
    case model::ShapeKind::Sphere:
        return v1::SHAPE_KIND_SPHERE;
    case model::ShapeKind::Cylinder:
        return v1::SHAPE_KIND_CYLINDER;
    case model::ShapeKind::Box:
        return v1::SHAPE_KIND_BOX;
    }
    return v1::SHAPE_KIND_UNSPECIFIED;
}

void toProto(const model::Object& o, v1::Object& out) {
    out.set_id(o.id);
    auto& shape = *out.mutable_shape();
    shape.set_kind(toProto(o.shape.kind));
    shape.set_radius(o.shape.radius);
    shape.set_half_height(o.shape.half_height);
    toProto(o.shape.half_extents, *shape.mutable_half_extents());
    toProto(o.world_from_object, *out.mutable_world_from_object());
    out.set_mu_max(o.mu_max);
}

v1::Mode toProto(model::Mode m) {
    switch (m) {
    case model::Mode::Contact:
        return v1::MODE_CONTACT;
    case model::Mode::Grasp:
        return v1::MODE_GRASP;
    case model::Mode::Coupled:
        return v1::MODE_COUPLED;
    }
    return v1::MODE_UNSPECIFIED;
}

v1::MomentWeighting toProto(model::MomentWeighting w) {
    switch (w) {
    case model::MomentWeighting::Paper:
        return v1::MOMENT_WEIGHTING_PAPER;
    case model::MomentWeighting::InverseSquare:
        return v1::MOMENT_WEIGHTING_INVERSE_SQUARE;
    }
    return v1::MOMENT_WEIGHTING_UNSPECIFIED;
}

v1::MuOver toProto(model::MuOver m) {
    return m == model::MuOver::Step ? v1::MU_OVER_STEP : v1::MU_OVER_TAU;
}

v1::Torsor toProto(model::Torsor t) {
    return t == model::Torsor::Sum ? v1::TORSOR_SUM : v1::TORSOR_MEAN;
}

v1::TrackerFilter toProto(model::TrackerFilter f) {
    return f == model::TrackerFilter::OneEuro ? v1::TRACKER_FILTER_ONE_EURO
                                              : v1::TRACKER_FILTER_OFF;
}

v1::HandSide toProto(model::Side s) {
    return s == model::Side::Left ? v1::HAND_SIDE_LEFT : v1::HAND_SIDE_RIGHT;
}

std::optional<model::MuOver> fromProto(v1::MuOver m) {
    switch (m) {
    case v1::MU_OVER_STEP:
        return model::MuOver::Step;
    case v1::MU_OVER_TAU:
        return model::MuOver::Tau;
    default:
        return std::nullopt;
    }
}

std::optional<model::Torsor> fromProto(v1::Torsor t) {
    switch (t) {
    case v1::TORSOR_SUM:
        return model::Torsor::Sum;
    case v1::TORSOR_MEAN:
        return model::Torsor::Mean;
    default:
        return std::nullopt;
    }
}

std::optional<model::TrackerFilter> fromProto(v1::TrackerFilter f) {
    switch (f) {
    case v1::TRACKER_FILTER_OFF:
        return model::TrackerFilter::Off;
    case v1::TRACKER_FILTER_ONE_EURO:
        return model::TrackerFilter::OneEuro;
    default:
        return std::nullopt;
    }
}

model::Side fromProto(v1::HandSide s) {
    return s == v1::HAND_SIDE_LEFT ? model::Side::Left : model::Side::Right;
}

void toProto(const model::Params& p, v1::Params& out) {
    out.set_epsilon(p.epsilon);
    out.set_kt(p.kt);
    out.set_kr(p.kr);
    out.set_weighting(toProto(p.weighting));
    out.set_rho(p.rho);
    out.set_t_durable(p.t_durable);
    out.set_t_release(p.t_release);
    out.set_mode(toProto(p.mode));
    out.set_tangency_tolerance(p.tangency_tolerance);
    out.set_mu_max(p.mu_max);
    out.set_mu_over(toProto(p.mu_over));
    out.set_tau(p.tau);
    out.set_torsor(toProto(p.torsor));
    out.set_tracker_filter(toProto(p.tracker_filter));
    out.set_tracker_min_cutoff(p.tracker_min_cutoff);
    out.set_tracker_beta(p.tracker_beta);
    out.set_tracker_d_cutoff(p.tracker_d_cutoff);
}

model::Params fromProto(const v1::Params& p) {
    model::Params m;
    m.epsilon = p.epsilon();
    m.kt = p.kt();
    m.kr = p.kr();
    if (auto w = fromProto(p.weighting()))
        m.weighting = *w;
    m.rho = p.rho();
    m.t_durable = p.t_durable();
    m.t_release = p.t_release();
    if (auto mode = fromProto(p.mode()))
        m.mode = *mode;
    m.tangency_tolerance = p.tangency_tolerance();
    // Recordings older than the field have no default friction: the model never reads it.
    if (p.mu_max() > 0.0)
        m.mu_max = p.mu_max();
    // Recordings older than these fields ran the paper's per-step µ and plain sums; replaying
    // them that way reproduces their frames.
    m.mu_over = fromProto(p.mu_over()).value_or(model::MuOver::Step);
    if (p.tau() > 0.0)
        m.tau = p.tau();
    m.torsor = fromProto(p.torsor()).value_or(model::Torsor::Sum);
    // Recordings (and daemons) older than the tracker filter ran without it, and say nothing
    // of its numbers: the defaults stand for them.
    if (const auto filter = fromProto(p.tracker_filter())) {
        m.tracker_filter = *filter;
        m.tracker_min_cutoff = p.tracker_min_cutoff();
        m.tracker_beta = p.tracker_beta();
        m.tracker_d_cutoff = p.tracker_d_cutoff();
    }
    return m;
}

v1::SensorState toProto(model::SensorState s) {
    switch (s) {
    case model::SensorState::Free:
        return v1::SENSOR_STATE_FREE;
    case model::SensorState::Correction:
        return v1::SENSOR_STATE_CORRECTION;
    case model::SensorState::Contact:
        return v1::SENSOR_STATE_CONTACT;
    }
    return v1::SENSOR_STATE_UNSPECIFIED;
}

v1::Transition toProto(model::Transition t) {
    // The enums share their order: None, A..H.
    const int value = static_cast<int>(t);
    if (value < 0 || value > static_cast<int>(model::Transition::H))
        return v1::TRANSITION_UNSPECIFIED;
    return static_cast<v1::Transition>(v1::TRANSITION_NONE + value);
}

v1::GraspState toProto(model::GraspState g) {
    switch (g) {
    case model::GraspState::FreeHand:
        return v1::GRASP_STATE_FREE_HAND;
    case model::GraspState::Grasping:
        return v1::GRASP_STATE_GRASPING;
    case model::GraspState::SecureGrasp:
        return v1::GRASP_STATE_SECURE_GRASP;
    }
    return v1::GRASP_STATE_UNSPECIFIED;
}

void toProto(const model::Calibration& c, v1::GloveCalibration& out) {
    out.set_layout(std::string(model::layoutName(c.layout)));
    out.clear_gain();
    out.clear_offset();
    for (int i = 0; i < model::channelCount(c.layout); ++i) {
        out.add_gain(c.gain[static_cast<std::size_t>(i)]);
        out.add_offset(c.offset[static_cast<std::size_t>(i)]);
    }
    out.set_dip_from_pip(c.dip_from_pip);
}

model::Vec3 fromProto(const v1::Vec3& v) {
    return {v.x(), v.y(), v.z()};
}

model::Quat fromProto(const v1::Quat& q) {
    // An absent orientation arrives as all zeros; identity is what the sender meant.
    if (q.w() == 0.0 && q.x() == 0.0 && q.y() == 0.0 && q.z() == 0.0)
        return model::Quat{1.0, 0.0, 0.0, 0.0};
    return glm::normalize(model::Quat{q.w(), q.x(), q.y(), q.z()});
}

model::Pose fromProto(const v1::Pose& p) {
    return model::Pose{fromProto(p.position()), fromProto(p.orientation())};
}

std::optional<model::Mode> fromProto(v1::Mode m) {
    switch (m) {
    case v1::MODE_CONTACT:
        return model::Mode::Contact;
    case v1::MODE_GRASP:
        return model::Mode::Grasp;
    case v1::MODE_COUPLED:
        return model::Mode::Coupled;
    default:
        return std::nullopt;
    }
}

std::optional<model::MomentWeighting> fromProto(v1::MomentWeighting w) {
    switch (w) {
    case v1::MOMENT_WEIGHTING_PAPER:
        return model::MomentWeighting::Paper;
    case v1::MOMENT_WEIGHTING_INVERSE_SQUARE:
        return model::MomentWeighting::InverseSquare;
    default:
        return std::nullopt;
    }
}

namespace {

bool positiveFinite(double v) {
    return std::isfinite(v) && v > 0.0;
}

bool finite(const model::Vec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

} // namespace

std::optional<model::Object> objectFromProto(const v1::Object& o, std::string& error,
                                             Orientation orientation) {
    model::Object out;
    out.id = o.id();
    const std::string who = "object " + std::to_string(o.id()) + ": ";
    // The scene file's rule: -1 is the frames' "no object" (a FREE sensor's object_id), so an
    // object with it would read as no contact at all.
    if (o.id() < 0)
        return error = who + "id: expected an integer in 0..2147483647", std::nullopt;
    const auto& s = o.shape();
    switch (s.kind()) {
    case v1::SHAPE_KIND_SPHERE:
        out.shape.kind = model::ShapeKind::Sphere;
        if (!positiveFinite(s.radius()))
            return error = who + "sphere radius must be > 0", std::nullopt;
        break;
    case v1::SHAPE_KIND_CYLINDER:
        out.shape.kind = model::ShapeKind::Cylinder;
        if (!positiveFinite(s.radius()) || !positiveFinite(s.half_height()))
            return error = who + "cylinder radius and half_height must be > 0", std::nullopt;
        break;
    case v1::SHAPE_KIND_BOX: {
        out.shape.kind = model::ShapeKind::Box;
        const auto& h = s.half_extents();
        if (!positiveFinite(h.x()) || !positiveFinite(h.y()) || !positiveFinite(h.z()))
            return error = who + "box half_extents must all be > 0", std::nullopt;
        break;
    }
    default:
        return error = who + "unknown shape kind", std::nullopt;
    }
    out.shape.radius = s.radius();
    out.shape.half_height = s.half_height();
    out.shape.half_extents = fromProto(s.half_extents());
    const auto& q = o.world_from_object().orientation();
    if (!std::isfinite(q.w()) || !std::isfinite(q.x()) || !std::isfinite(q.y()) ||
        !std::isfinite(q.z()))
        return error = who + "orientation must be finite", std::nullopt;
    out.world_from_object = fromProto(o.world_from_object());
    if (orientation == Orientation::AsWritten) {
        const model::Quat written{q.w(), q.x(), q.y(), q.z()};
        if (std::abs(glm::dot(written, written) - 1.0) <= 1e-12)
            out.world_from_object.orientation = written;
    }
    if (!finite(out.world_from_object.position))
        return error = who + "position must be finite", std::nullopt;
    if (!std::isfinite(o.mu_max()) || o.mu_max() < 0.0)
        return error = who + "mu_max must be >= 0", std::nullopt;
    out.mu_max = o.mu_max();
    // Within physical bounds too: a sphere of 1e300 m would reach the model otherwise.
    if (const std::string problem = model::bounds::objectProblem(out); !problem.empty())
        return error = who + problem, std::nullopt;
    return out;
}

} // namespace handd::messages
