// Hand geometry and glove calibration as recording payloads, bit-exact, for faithful replay.
#pragma once

#include <string>
#include <string_view>

#include "daemon/model/calibration.hpp"
#include "daemon/model/hand.hpp"

namespace handd::runtime {

// Little-endian IEEE-754 bit patterns in a fixed field order: decode(encode(x)) == x bit
// for bit. Decoding returns false on a payload of the wrong size or with bad counts.
std::string encodeHand(const model::HandGeometry& hand);
bool decodeHand(std::string_view payload, model::HandGeometry& out);
std::string encodeCalibration(const model::Calibration& calibration);
bool decodeCalibration(std::string_view payload, model::Calibration& out);

} // namespace handd::runtime
