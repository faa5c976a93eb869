// Appends an input recording to a file: the header once, then records.
#pragma once

#include <cstdio>
#include <string>

#include "drivers/replay/recording_format.hpp"

namespace handd::drivers::replay {

class RecordingWriter {
public:
    // Throws std::runtime_error naming the file when it cannot be created.
    RecordingWriter(const std::string& path, const RecordingHeader& header);
    ~RecordingWriter();
    RecordingWriter(const RecordingWriter&) = delete;
    RecordingWriter& operator=(const RecordingWriter&) = delete;

    void write(RecordType type, std::string_view payload);
    void flush();
    bool failed() const { return failed_; }

private:
    std::FILE* file_ = nullptr;
    bool failed_ = false;
};

} // namespace handd::drivers::replay
