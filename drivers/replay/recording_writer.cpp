// Appends an input recording to a file: the header once, then records.
#include "drivers/replay/recording_writer.hpp"

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace handd::drivers::replay {

RecordingWriter::RecordingWriter(const std::string& path, const RecordingHeader& header)
    : file_(std::fopen(path.c_str(), "wb")) {
    if (!file_)
        throw std::runtime_error(path + ": cannot create the recording: " + std::strerror(errno));
    const std::string bytes = encodeHeader(header);
    failed_ = std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size();
}

RecordingWriter::~RecordingWriter() {
    if (file_)
        std::fclose(file_);
}

void RecordingWriter::write(RecordType type, std::string_view payload) {
    const std::string bytes = encodeRecord(type, payload);
    if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size())
        failed_ = true;
}

void RecordingWriter::flush() {
    if (std::fflush(file_) != 0)
        failed_ = true;
}

} // namespace handd::drivers::replay
