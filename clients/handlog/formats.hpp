// How handlog prints frames: canonical protobuf JSON lines, or a CSV table.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "handd/v1/handd.pb.h"

namespace handd::handlog {

// One line, no newline: protobuf's canonical JSON, default values included so every
// frame has the same keys (Frames by the fast emitter, see json/frame_json.hpp).
std::string jsonLine(const google::protobuf::Message& message);

// CSV columns follow the Welcome: its sensor count and its scene's object ids.
class CsvTable {
public:
    explicit CsvTable(const v1::Welcome& welcome);
    void header(std::ostream& out) const;
    void row(const v1::Frame& frame, std::ostream& out) const;

private:
    int sensors_ = 0;
    std::vector<int> object_ids_;
};

} // namespace handd::handlog
