// handlog recordings: a magic line, then delimited ServerMessages (the Welcome first).
#pragma once

#include <fstream>
#include <string>
#include <string_view>

#include "handd/v1/handd.pb.h"

namespace handd::recording {

inline constexpr std::string_view kSessionRecordingMagic = "handd-recording v1\n";

// Every write is checked: a full disk, /dev/full or a closed FIFO is a std::runtime_error
// "PATH: write failed: <strerror>" from the call that met it (writeRaw, write, flush or
// close), so a client stops with an error instead of a recording silently cut short.
// A FIFO without a reader is refused at once (not waited for); once open, writes block.
class SessionRecordingWriter {
public:
    // Throws std::runtime_error when the file cannot be created.
    SessionRecordingWriter(const std::string& path, const v1::Welcome& welcome);
    ~SessionRecordingWriter(); // flushes and closes, ignoring errors: call close() to see them
    SessionRecordingWriter(const SessionRecordingWriter&) = delete;
    SessionRecordingWriter& operator=(const SessionRecordingWriter&) = delete;

    void writeRaw(std::string_view delimited); // bytes as received
    void write(const v1::ServerMessage& message);
    void flush();
    void close(); // flush, then close(2), whose error (NFS, a quota) is reported too

private:
    void writeOut();
    std::string path_;
    int fd_ = -1;
    std::string buffer_;
};

class SessionRecordingReader {
public:
    // Throws std::runtime_error when the file cannot be opened ("PATH: cannot open the
    // recording: <strerror>"), is not a regular file ("PATH: not a regular file (a
    // directory)") or is not a recording.
    explicit SessionRecordingReader(const std::string& path);
    const v1::Welcome& welcome() const { return welcome_; }
    // false at the end; throws on a truncated or corrupt record.
    bool next(v1::ServerMessage& out);
    std::uint64_t fileSize() const { return size_; }
    std::uint64_t position();

private:
    bool readRecord(std::string& bytes);
    std::ifstream in_;
    v1::Welcome welcome_;
    std::uint64_t size_ = 0;
};

} // namespace handd::recording
