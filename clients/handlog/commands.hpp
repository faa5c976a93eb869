// handlog's three commands: live logging, playing a recording, converting one to CSV.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "handd/v1/handd.pb.h"

namespace handd::handlog {

enum class Format { Json, Csv, None };

struct LiveOptions {
    std::string connect;
    std::string tls_ca;            // tls:// endpoints (client::Options::tls_ca_file)
    std::string tls_cert, tls_key; // client::Options::tls_cert_file, tls_key_file
    std::string read_token;        // client::Options::read_token
    Format format = Format::Json;
    std::uint64_t count = 0; // 0: no limit
    double duration_s = 0.0; // 0: no limit
    bool every_frame = false;
    double rate_hz = 0.0;              // 0: every tick
    std::string record;                // "" none
    std::vector<v1::Content> contents; // empty: everything
    // Every object of the scene in each frame printed (JSON `objects`, CSV cells), from the
    // scene kept from the deltas; else what each frame carries (docs/protocol.md, deltas).
    bool all_objects = false;
};

// "measured,corrected,sensors,objects,openxr" -> the Content values, in that order.
// Throws std::invalid_argument naming the unknown item.
std::vector<v1::Content> parseContents(std::string_view list);

// handlog's exit status when the stream ended before what was asked: the daemon went away
// (stopped, killed, or dropped this logger) before --count frames or the end of --duration, or,
// with neither, without saying it was stopping (Goodbye SHUTDOWN). 1 stays for errors (no
// daemon, an output that failed), 2 for a bad command line.
inline constexpr int kCutShortExit = 3;

// 0 when it had what was asked: --count frames, --duration over, SIGINT/SIGTERM, or with
// neither limit the daemon's Goodbye SHUTDOWN; kCutShortExit when the stream ended before.
int runLive(const LiveOptions& options);
// `all_objects`: as LiveOptions::all_objects, from the scene kept through the recording.
int runPlay(const std::string& file, bool all_objects = false);
int runConvert(const std::string& file, const std::string& csv_out, bool all_objects = false);

} // namespace handd::handlog
