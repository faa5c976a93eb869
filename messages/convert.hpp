// Conversions between model value types and their v1 messages, both ways.
#pragma once

#include <optional>
#include <string>

#include "handd/v1/handd.pb.h"
#include "model/calibration.hpp"
#include "model/model.hpp"

namespace handd::messages {

void toProto(const model::Vec3& v, v1::Vec3& out);
void toProto(const model::Quat& q, v1::Quat& out);
void toProto(const model::Pose& p, v1::Pose& out);
void toProto(const model::Object& o, v1::Object& out);
void toProto(const model::Params& p, v1::Params& out);
// The layout's channels only (gain, offset); `reading` is left alone.
void toProto(const model::Calibration& c, v1::GloveCalibration& out);

model::Vec3 fromProto(const v1::Vec3& v);
model::Quat fromProto(const v1::Quat& q); // a missing (all-zero) quaternion is identity
model::Pose fromProto(const v1::Pose& p);
model::Params fromProto(const v1::Params& p); // as recorded or sent; not range-checked

// How an object's orientation is taken: normalised (what a client or a file sent), or as
// written when it is a unit quaternion to within 1e-12, as the daemon itself writes a scene
// (a recording's starting scene: normalising it again moves its last bits, and a replay would
// differ from the run it replays). A quaternion further from unit is normalised either way.
enum class Orientation : unsigned char { Normalise, AsWritten };

// Validates (known shape kind, positive finite sizes, mu_max >= 0): nullopt + why.
std::optional<model::Object> objectFromProto(const v1::Object& o, std::string& error,
                                             Orientation orientation = Orientation::Normalise);

v1::SensorState toProto(model::SensorState s);
v1::Transition toProto(model::Transition t);
v1::GraspState toProto(model::GraspState g);
v1::Mode toProto(model::Mode m);
v1::MomentWeighting toProto(model::MomentWeighting w);
v1::ShapeKind toProto(model::ShapeKind k);
v1::MuOver toProto(model::MuOver m);
v1::Torsor toProto(model::Torsor t);
v1::TrackerFilter toProto(model::TrackerFilter f);
v1::HandSide toProto(model::Side s);

std::optional<model::Mode> fromProto(v1::Mode m);
std::optional<model::MomentWeighting> fromProto(v1::MomentWeighting w);
std::optional<model::MuOver> fromProto(v1::MuOver m);
std::optional<model::Torsor> fromProto(v1::Torsor t);
std::optional<model::TrackerFilter> fromProto(v1::TrackerFilter f);
model::Side fromProto(v1::HandSide s); // UNSPECIFIED: right

} // namespace handd::messages
