// What only tests may do with a Client: send bytes that are no valid message, speak another
// protocol major or an older minor.
#pragma once

#include <cstdint>
#include <string_view>

#include "handd/client.hpp"

namespace handd::testing {

// Writes `bytes` to the connection as they are (a bad length prefix, a malformed message).
void sendRaw(client::Client& client, std::string_view bytes);

// connect() with a Hello of protocol major `major` (the daemon refuses any but its own).
void connectAsMajor(client::Client& client, std::string_view endpoint, std::uint32_t major,
                    const client::Options& options = {});

// connect() with a Hello of protocol minor `minor`: a client of an older minor (before 8, a
// daemon sends it every object in every frame).
void connectAsMinor(client::Client& client, std::string_view endpoint, std::uint32_t minor,
                    const client::Options& options = {});

} // namespace handd::testing
