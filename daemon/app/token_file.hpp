// The control and read token files: mode 0600 or stricter, a token of at least 128 bits.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace handd::app {

// A token file holds one line; anything larger is not one (docs/configuration.md).
inline constexpr std::uint64_t kMaxTokenFileBytes = 4096;

// The token of the file's first line. Throws config::ConfigError "ORIGIN: PATH: why" (ORIGIN
// the key or flag that named it, "handd.toml: server.read_token_file"; without one, "PATH:
// token file: why") when it is unreadable, readable or writable by group or others, or its
// token is too weak.
std::string readTokenFile(const std::string& path, const std::string& origin = "");

// Empty when `token` carries at least 128 bits in an accepted form: 32 or more hex digits, or
// 22 or more base64 / base64url characters (padding '=' not counted); else what is wrong.
std::string tokenProblem(std::string_view token);

// What the permission bits of `mode` among `refused` (e.g. 077) let whom do, in words:
// "mode 0640 lets its group read it", "mode 0666 lets its group and others read and write
// it"; empty when none of them is set.
std::string permissionProblem(unsigned mode, unsigned refused);

} // namespace handd::app
