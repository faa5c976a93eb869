// Physical bounds of every model input (hand, objects, calibration), checked before use.
#pragma once

#include <string>

#include "model/calibration.hpp"
#include "model/hand.hpp"
#include "model/shape.hpp"

namespace handd::model::bounds {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kMinLength = 1e-3;    // m: segments, radii, half sizes
inline constexpr double kMaxLength = 10.0;    // m
inline constexpr double kMaxPosition = 100.0; // m, |x|, |y|, |z| each (hand offsets, objects)
inline constexpr double kMaxJointLimit = kPi; // rad: every limit within [-pi, pi]
inline constexpr double kMaxGain = 1e6;       // calibration gains and offsets, in magnitude
inline constexpr double kMaxMu = 100.0;       // the parameter table's mu_max bound
inline constexpr int kMaxSceneObjects = 16384;

// Each returns "" when the value is within bounds, else "KEY: expected ..." with the key
// as the hand/scene file spells it (the caller prefixes file or message).
std::string handProblem(const model::HandGeometry& hand);
std::string objectProblem(const model::Object& object);
std::string calibrationProblem(const model::Calibration& calibration);

} // namespace handd::model::bounds
