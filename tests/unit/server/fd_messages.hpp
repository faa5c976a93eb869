// The next ServerMessage from a raw socket, by the protocol's framing, for the server tests.
#pragma once

#include <chrono>

#include <poll.h>
#include <sys/socket.h>

#include "handd/v1/handd.pb.h"
#include "wire/framing.hpp"

namespace handd::testing {

// Reads `fd` into `reader` until a whole message is there or `until` passes; false on a
// timeout, EOF or a message that does not parse.
inline bool nextServerMessage(int fd, wire::DelimitedReader& reader, v1::ServerMessage& out,
                              std::chrono::steady_clock::time_point until) {
    for (;;) {
        std::string_view message;
        if (reader.next(message) == wire::DelimitedReader::Status::Message)
            return out.ParseFromArray(message.data(), static_cast<int>(message.size()));
        const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
            until - std::chrono::steady_clock::now());
        pollfd p{fd, POLLIN, 0};
        if (left.count() <= 0 || ::poll(&p, 1, static_cast<int>(left.count())) <= 0)
            return false;
        char* space = reader.space(1 << 16);
        const ssize_t n = ::recv(fd, space, 1 << 16, 0);
        if (n <= 0)
            return false;
        reader.commit(static_cast<std::size_t>(n));
    }
}

} // namespace handd::testing
