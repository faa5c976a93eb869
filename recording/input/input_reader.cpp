// Sequential reader of an input recording that stops cleanly at a cut-short tail.
#include "recording/input/input_reader.hpp"

#include <algorithm>
#include <stdexcept>

#include "os/regular_file.hpp"

namespace handd::recording {

bool decodeHeaderBlock(std::string_view block, InputRecordingHeader& out); // recording_format.cpp

namespace {

std::uint64_t le(std::string_view bytes) {
    std::uint64_t v = 0;
    for (std::size_t i = 0; i < bytes.size(); ++i)
        v |= std::uint64_t{static_cast<unsigned char>(bytes[i])} << (8 * i);
    return v;
}

constexpr std::size_t kPrefix = 8 + 2 + 4; // magic, version, header block length

} // namespace

std::size_t parseHeader(std::string_view bytes, InputRecordingHeader& out) {
    if (bytes.size() < kPrefix)
        return 0;
    if (bytes.substr(0, kInputRecordingMagic.size()) != kInputRecordingMagic)
        throw std::runtime_error("not a handd recording (no HANDDREC magic)");
    const auto version = le(bytes.substr(8, 2));
    if (version != kInputRecordingVersion && version != kInputRecordingVersionHands)
        throw std::runtime_error("recording format version " + std::to_string(version) +
                                 " not supported (this handd reads " +
                                 std::to_string(kInputRecordingVersion) + " and " +
                                 std::to_string(kInputRecordingVersionHands) + ")");
    const auto block_size = static_cast<std::size_t>(le(bytes.substr(10, 4)));
    if (bytes.size() - kPrefix < block_size)
        return 0;
    // Version 1 is one hand, version 2 more: a header that says otherwise is not one of ours.
    if (!decodeHeaderBlock(bytes.substr(kPrefix, block_size), out) ||
        out.more_hands.empty() != (version == kInputRecordingVersion))
        throw std::runtime_error("malformed recording header");
    return kPrefix + block_size;
}

InputRecordingReader::InputRecordingReader(const std::string& path)
    : path_(path) {
    // Opened non-blocking and checked regular first (a FIFO would block, /dev/zero never end);
    // the stream then reads that very file. os::FileError is a std::runtime_error.
    const os::RegularFile file(path, kMaxFileBytes, "input recording");
    in_.open(file.procPath(), std::ios::binary);
    if (!in_)
        throw std::runtime_error(path + ": cannot open the recording");
    size_ = file.stamp().size;
    std::string prefix(kPrefix, '\0');
    in_.read(prefix.data(), static_cast<std::streamsize>(kPrefix));
    prefix.resize(static_cast<std::size_t>(in_.gcount()));
    try {
        if (prefix.size() < kPrefix)
            throw std::runtime_error("truncated header");
        InputRecordingHeader unused;
        parseHeader(prefix, unused); // checks magic and version
        const auto block_size =
            static_cast<std::size_t>(le(std::string_view(prefix).substr(10, 4)));
        if (block_size > kMaxHeaderBlock)
            throw std::runtime_error("header block declares " + std::to_string(block_size) +
                                     " bytes, more than the " + std::to_string(kMaxHeaderBlock) +
                                     " a header may have: corrupt");
        if (block_size > size_ - std::min<std::uint64_t>(size_, kPrefix))
            throw std::runtime_error("truncated header (declares " + std::to_string(block_size) +
                                     " bytes, the file has " + std::to_string(size_) + ")");
        std::string all = prefix;
        all.resize(kPrefix + block_size);
        in_.read(all.data() + kPrefix, static_cast<std::streamsize>(block_size));
        all.resize(kPrefix + static_cast<std::size_t>(in_.gcount()));
        if (parseHeader(all, header_) == 0)
            throw std::runtime_error("truncated header");
        offset_ = kPrefix + block_size;
    } catch (const std::runtime_error& e) {
        throw std::runtime_error(path + ": " + e.what());
    }
}

bool InputRecordingReader::next(Record& out) {
    char head[5];
    in_.read(head, 5);
    const auto got = static_cast<std::uint64_t>(in_.gcount());
    if (got == 0)
        return false;
    const std::uint64_t start = offset_;
    if (got < 5) {
        truncated_ = true;
        truncation_ = {start, got, 5 - got, false};
        return false;
    }
    out.type = static_cast<std::uint8_t>(head[0]);
    const auto size = static_cast<std::size_t>(le(std::string_view(head + 1, 4)));
    if (size > kMaxRecord)
        throw std::runtime_error(path_ + ": record at offset " + std::to_string(offset_) +
                                 " declares " + std::to_string(size) + " bytes, more than the " +
                                 std::to_string(kMaxRecord) + " a record may have: corrupt");
    // A size past the end of the file is a record cut short (a crash): the end, not an
    // allocation of what was never written.
    if (size_ > 0 && size > size_ - std::min<std::uint64_t>(size_, offset_ + 5)) {
        truncated_ = true;
        const std::uint64_t have = size_ - std::min<std::uint64_t>(size_, start);
        truncation_ = {start, have, 5 + size - std::min<std::uint64_t>(have, 5 + size), true};
        return false;
    }
    offset_ += 5 + size;
    out.payload.resize(size);
    in_.read(out.payload.data(), static_cast<std::streamsize>(size));
    const auto read = static_cast<std::uint64_t>(in_.gcount());
    if (read < size) {
        truncated_ = true;
        truncation_ = {start, 5 + read, size - read, true};
        return false;
    }
    return true;
}

} // namespace handd::recording
