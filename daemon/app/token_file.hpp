// The control and read token files: mode 0600 or stricter, a token of at least 128 bits.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "os/secret_file.hpp"

namespace handd::app {

// A token file holds one line; anything larger is not one (docs/configuration.md).
inline constexpr std::uint64_t kMaxTokenFileBytes = os::kMaxTokenFileBytes;

// The token of the file's first line. Throws config::ConfigError "ORIGIN: PATH: why" (ORIGIN
// the key or flag that named it, "handd.toml: server.read_token_file"; without one, "PATH:
// token file: why") when it is unreadable, readable or writable by group or others, or its
// token is too weak (os/secret_file.hpp: the rules).
std::string readTokenFile(const std::string& path, const std::string& origin = "");

} // namespace handd::app
