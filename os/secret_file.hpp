// The rules for secrets kept in files (handd's token files, handd-web's): mode and strength.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace handd::os {

// A token file holds one line; anything larger is not one (docs/configuration.md).
inline constexpr std::uint64_t kMaxTokenFileBytes = 4096;

// Empty when `token` carries at least 128 bits in an accepted form: 32 or more hex digits, or
// 22 or more base64 / base64url characters (padding '=' not counted); else what is wrong.
std::string tokenStrengthProblem(std::string_view token);

// What the permission bits of `mode` among `refused` (e.g. 077) let whom do, in words:
// "mode 0640 lets its group read it", "mode 0666 lets its group and others read and write
// it"; empty when none of them is set.
std::string permissionProblem(unsigned mode, unsigned refused);

} // namespace handd::os
