// Sequential reader of an input recording that stops cleanly at a cut-short tail.
#pragma once

#include <fstream>
#include <string>

#include "drivers/replay/recording_format.hpp"

namespace handd::drivers::replay {

class RecordingReader {
public:
    // Throws std::runtime_error ("FILE: not a handd recording", "FILE: format version N
    // not supported", "FILE: truncated header").
    explicit RecordingReader(const std::string& path);

    const RecordingHeader& header() const { return header_; }
    // The next complete record; false at the end, or at an incomplete last record
    // (truncated() then says so).
    bool next(Record& out);
    bool truncated() const { return truncated_; }

private:
    std::ifstream in_;
    RecordingHeader header_;
    bool truncated_ = false;
};

// Parses a header from the start of `bytes`; returns its size in bytes, or 0 when the
// bytes are too short; throws std::runtime_error when they are not a recording.
std::size_t parseHeader(std::string_view bytes, RecordingHeader& out);

} // namespace handd::drivers::replay
