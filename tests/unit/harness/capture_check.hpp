// Test helper: a device's captures under tests/data decoded and compared with their expected files.
#pragma once

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "drivers/common/frame_buffer.hpp"
#include "drivers/common/pose_math.hpp"
#include "tools/handd_fake/capture_file.hpp"

namespace handd::testing {

// Captures live in synthetic/ (made by handd-fake) and hardware/ (recorded from a device);
// see tests/data/README.md.
inline const std::filesystem::path kDataDir =
    std::filesystem::path(HANDD_SOURCE_DIR) / "tests" / "data";
inline const std::filesystem::path kSyntheticDir = kDataDir / "synthetic";

// A decoder run over a capture in reads of `chunk` bytes: its output lines, ending with
// "resyncs N".
using CaptureDecoder =
    std::function<std::vector<std::string>(const fake::Capture& capture, std::size_t chunk)>;

inline std::string poseLine(int index, const std::array<double, 3>& p, const drivers::Quat& q) {
    char line[200];
    std::snprintf(line, sizeof line, "pose %d %.6f %.6f %.6f %.6f %.6f %.6f %.6f", index, p[0],
                  p[1], p[2], q[0], q[1], q[2], q[3]);
    return line;
}

// Feeds the bytes chunk bytes at a time, as reads from a port would.
template <class Decoder, class OnEvent>
void feedChunks(Decoder& d, const std::vector<std::uint8_t>& bytes, std::size_t chunk, OnEvent f) {
    for (std::size_t i = 0; i < bytes.size(); i += chunk)
        drivers::feedDecoder(d, std::span(bytes).subspan(i, std::min(chunk, bytes.size() - i)), f);
}

// Words equal, numbers within 1.5e-6 (the expected files print six decimals).
inline void expectSameLine(const std::string& got, const std::string& want,
                           const std::string& where) {
    std::istringstream g(got), w(want);
    std::string a, b;
    for (;;) {
        const bool more_g = static_cast<bool>(g >> a);
        const bool more_w = static_cast<bool>(w >> b);
        ASSERT_EQ(more_g, more_w) << where << "\n got: " << got << "\nwant: " << want;
        if (!more_g)
            return;
        char* end_a = nullptr;
        char* end_b = nullptr;
        const double x = std::strtod(a.c_str(), &end_a);
        const double y = std::strtod(b.c_str(), &end_b);
        if (*end_a == 0 && *end_b == 0)
            ASSERT_NEAR(x, y, 1.5e-6) << where << "\n got: " << got << "\nwant: " << want;
        else
            ASSERT_EQ(a, b) << where << "\n got: " << got << "\nwant: " << want;
    }
}

// The captures whose "device:" header is `device`, synthetic and recorded, in path order.
inline std::vector<std::filesystem::path> capturesOf(const std::string& device) {
    std::vector<std::filesystem::path> out;
    for (const auto& entry : std::filesystem::recursive_directory_iterator(kDataDir))
        if (entry.path().extension() == ".cap" &&
            fake::readCapture(entry.path()).header.at("device") == device)
            out.push_back(entry.path());
    std::sort(out.begin(), out.end());
    return out;
}

// What every capture holds: its header names the device, firmware, source and config; its
// expected file has lines and ends in a resync count above zero (the capture has garbage).
inline void readCaptureCase(const std::filesystem::path& path, fake::Capture& c,
                            std::vector<std::string>& want) {
    c = fake::readCapture(path);
    for (const char* key : {"device", "firmware", "source", "config"})
        EXPECT_TRUE(c.header.count(key)) << path << " has no '" << key << ":' header";
    want = fake::readExpected(std::filesystem::path(path).replace_extension(".expected"));
    ASSERT_GT(want.size(), 1u) << path;
    EXPECT_NE(want.back(), "resyncs 0") << path << ": a capture without garbage";
}

// Every capture of the device (those `take` takes, when given) as readCaptureCase reads it,
// and the decoder gives the expected lines in reads of 1, 7 and 64 bytes and all at once.
inline void checkCaptures(const std::string& device, std::size_t at_least,
                          const CaptureDecoder& decode,
                          const std::function<bool(const fake::Capture&)>& take = {}) {
    std::size_t checked = 0;
    for (const auto& path : capturesOf(device)) {
        if (take && !take(fake::readCapture(path)))
            continue;
        ++checked;
        fake::Capture c;
        std::vector<std::string> want;
        ASSERT_NO_FATAL_FAILURE(readCaptureCase(path, c, want));
        for (std::size_t chunk :
             {std::size_t{1}, std::size_t{7}, std::size_t{64}, c.bytes.size()}) {
            const auto got = decode(c, chunk);
            const std::string where =
                path.filename().string() + " in reads of " + std::to_string(chunk);
            ASSERT_EQ(got.size(), want.size()) << where;
            for (std::size_t i = 0; i < got.size(); ++i)
                expectSameLine(got[i], want[i], where + ", line " + std::to_string(i + 1));
        }
    }
    EXPECT_GE(checked, at_least) << "captures of " << device << " in " << kDataDir;
}

} // namespace handd::testing
