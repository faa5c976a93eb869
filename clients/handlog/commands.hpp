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
    Format format = Format::Json;
    std::uint64_t count = 0; // 0: no limit
    double duration_s = 0.0; // 0: no limit
    bool every_frame = false;
    double rate_hz = 0.0;              // 0: every tick
    std::string record;                // "" none
    std::vector<v1::Content> contents; // empty: everything
};

// "measured,corrected,sensors,objects,openxr" -> the Content values, in that order.
// Throws std::invalid_argument naming the unknown item.
std::vector<v1::Content> parseContents(std::string_view list);

int runLive(const LiveOptions& options);
int runPlay(const std::string& file);
int runConvert(const std::string& file, const std::string& csv_out);

} // namespace handd::handlog
