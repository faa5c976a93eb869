// Raw sockets for hostile-peer tests: connect from a chosen loopback address, send bytes, wait
// for the server's Goodbye and close; and the daemon's memory and descriptors from /proc.
#pragma once

#include <chrono>
#include <optional>
#include <string>
#include <string_view>

#include <sys/types.h>

#include "handd/v1/handd.pb.h"

namespace handd::testing {

// A connected, blocking TCP socket bound to `source_ip` first (any 127.x.y.z works on Linux,
// so a test can be many peers); -1 on failure.
int connectTcp(int port, const std::string& source_ip = "127.0.0.1");
int connectUnix(const std::string& path);
bool sendAll(int fd, std::string_view bytes);
// A message with its varint length prefix.
std::string delimited(const google::protobuf::MessageLite& message);
std::string helloBytes(const std::string& name = "raw");

// What the server did with a connection by `deadline`: the Goodbye it sent (if any), and
// whether it closed (EOF or reset).
struct Ending {
    std::optional<v1::Goodbye> goodbye;
    bool closed = false;
};
Ending awaitEnding(int fd, std::chrono::steady_clock::time_point deadline);

std::size_t rssKb(pid_t pid);   // VmRSS of /proc/PID/status
std::size_t fdCount(pid_t pid); // entries of /proc/PID/fd
void raiseFileLimit();          // this process's soft RLIMIT_NOFILE to its hard one

} // namespace handd::testing
