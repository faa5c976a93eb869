// `handctl set KEY VALUE`: the key names and their value parsing.
#pragma once

#include <string>

#include "handd/v1/handd.pb.h"

namespace handd::handctl {

// Throws std::invalid_argument listing the known keys or the expected value.
v1::SetParameter parseParameter(const std::string& key, const std::string& value);

} // namespace handd::handctl
