// handlog recordings: write as received, read back one message at a time.
#include "recording/session/session_recording.hpp"

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "os/regular_file.hpp"
#include "wire/framing.hpp"

namespace handd::recording {

namespace {

constexpr std::uint64_t kMaxRecord = 64 * 1024 * 1024;
constexpr std::size_t kBufferBytes = 64 * 1024;

} // namespace

SessionRecordingWriter::SessionRecordingWriter(const std::string& path, const v1::Welcome& welcome)
    : path_(path) {
    // O_NONBLOCK for the open only: a FIFO without a reader fails (ENXIO) instead of hanging.
    fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC | O_NONBLOCK, 0666);
    if (fd_ < 0) {
        const int err = errno;
        throw std::runtime_error("cannot create recording '" + path + "': " +
                                 (err == ENXIO ? std::string("a FIFO with no reader")
                                               : std::string(std::strerror(err))));
    }
    const int flags = ::fcntl(fd_, F_GETFL);
    if (flags >= 0)
        ::fcntl(fd_, F_SETFL, flags & ~O_NONBLOCK);
    buffer_.reserve(kBufferBytes);
    buffer_.append(kSessionRecordingMagic);
    v1::ServerMessage m;
    *m.mutable_welcome() = welcome;
    write(m);
}

SessionRecordingWriter::~SessionRecordingWriter() {
    if (fd_ < 0)
        return;
    try {
        writeOut();
    } catch (const std::runtime_error&) {
        // Lost either way; close() is where a caller learns of it.
    }
    ::close(fd_);
}

void SessionRecordingWriter::writeRaw(std::string_view delimited) {
    buffer_.append(delimited);
    if (buffer_.size() >= kBufferBytes)
        writeOut();
}

void SessionRecordingWriter::write(const v1::ServerMessage& message) {
    writeRaw(*wire::encodeDelimited(message));
}

void SessionRecordingWriter::flush() {
    writeOut();
}

void SessionRecordingWriter::close() {
    if (fd_ < 0)
        return;
    writeOut();
    const int fd = fd_;
    fd_ = -1;
    if (::close(fd) != 0)
        throw std::runtime_error(path_ + ": close failed: " + std::strerror(errno));
}

// Short writes resumed, EINTR retried; any other error is the caller's, with the file's name.
void SessionRecordingWriter::writeOut() {
    if (fd_ < 0)
        throw std::runtime_error(path_ + ": write after close");
    std::size_t done = 0;
    while (done < buffer_.size()) {
        const ssize_t n = ::write(fd_, buffer_.data() + done, buffer_.size() - done);
        if (n < 0 && errno == EINTR)
            continue;
        if (n <= 0) {
            const int err = n < 0 ? errno : EIO;
            buffer_.clear();
            throw std::runtime_error(path_ + ": write failed: " + std::strerror(err));
        }
        done += static_cast<std::size_t>(n);
    }
    buffer_.clear();
}

SessionRecordingReader::SessionRecordingReader(const std::string& path) {
    // Opened as the daemon opens its files (os/regular_file.hpp): anything but a regular file
    // (a directory, a FIFO, a device) is refused as what it is, a device without being opened;
    // the open is non-blocking (a FIFO swapped in does not hang it) and why it failed is said.
    const auto notRegular = [&](mode_t mode) {
        return std::runtime_error(path + ": not a regular file (" +
                                  std::string(os::fileTypeName(mode)) + ")");
    };
    struct stat st {};
    if (::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode))
        throw notRegular(st.st_mode);
    const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
    if (fd < 0)
        throw std::runtime_error(path + ": cannot open the recording: " + std::strerror(errno));
    if (::fstat(fd, &st) != 0) {
        const int err = errno;
        ::close(fd);
        throw std::runtime_error(path + ": cannot stat the recording: " + std::strerror(err));
    }
    if (!S_ISREG(st.st_mode)) {
        ::close(fd);
        throw notRegular(st.st_mode);
    }
    in_.open("/proc/self/fd/" + std::to_string(fd), std::ios::binary);
    const int err = errno;
    ::close(fd);
    if (!in_)
        throw std::runtime_error(path + ": cannot open the recording: " + std::strerror(err));
    in_.seekg(0, std::ios::end);
    size_ = static_cast<std::uint64_t>(in_.tellg());
    in_.seekg(0);
    std::string magic(kSessionRecordingMagic.size(), '\0');
    in_.read(magic.data(), static_cast<std::streamsize>(magic.size()));
    if (!in_ || magic != kSessionRecordingMagic)
        throw std::runtime_error("'" + path + "' is not a handd recording");
    v1::ServerMessage first;
    if (!next(first) || !first.has_welcome())
        throw std::runtime_error("'" + path + "': recording lacks its Welcome");
    welcome_ = first.welcome();
}

std::uint64_t SessionRecordingReader::position() {
    return static_cast<std::uint64_t>(in_.tellg());
}

bool SessionRecordingReader::readRecord(std::string& bytes) {
    switch (wire::readDelimited(in_, kMaxRecord, bytes)) {
    case wire::StreamStatus::Message:
        return true;
    case wire::StreamStatus::End:
        return false;
    case wire::StreamStatus::Truncated:
        throw std::runtime_error("recording truncated inside a record");
    case wire::StreamStatus::TooLarge:
        throw std::runtime_error("recording corrupt: a record longer than " +
                                 std::to_string(kMaxRecord) + " bytes");
    case wire::StreamStatus::BadLength:
        break;
    }
    throw std::runtime_error("recording corrupt: bad length");
}

bool SessionRecordingReader::next(v1::ServerMessage& out) {
    std::string bytes;
    if (!readRecord(bytes))
        return false;
    if (!out.ParseFromString(bytes))
        throw std::runtime_error("recording corrupt: a record does not parse");
    return true;
}

} // namespace handd::recording
