// handlog's three commands: live logging, playing a recording, converting one to CSV.
#pragma once

#include <cstdint>
#include <string>

namespace handd::handlog {

enum class Format { Json, Csv, None };

struct LiveOptions {
    std::string connect;
    Format format = Format::Json;
    std::uint64_t count = 0; // 0: no limit
    double duration_s = 0.0; // 0: no limit
    bool every_frame = false;
    double rate_hz = 0.0; // 0: every tick
    std::string record;   // "" none
};

int runLive(const LiveOptions& options);
int runPlay(const std::string& file);
int runConvert(const std::string& file, const std::string& csv_out);

} // namespace handd::handlog
