// The recorders' files must be files of their own: not each other's, not the replayed one.
#include "daemon/app/recording_paths.hpp"

#include <filesystem>
#include <string_view>
#include <system_error>

#include <sys/stat.h>

#include "config/config_error.hpp"

namespace handd::app {
namespace {

bool sameFile(const std::string& a, const std::string& b) {
    struct stat sa {};
    struct stat sb {};
    if (::stat(a.c_str(), &sa) == 0 && ::stat(b.c_str(), &sb) == 0)
        return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
    // Not there yet (one or both): the paths, absolute, with what exists of them resolved.
    std::error_code ea, eb;
    const auto ca = std::filesystem::weakly_canonical(std::filesystem::absolute(a, ea), ea);
    const auto cb = std::filesystem::weakly_canonical(std::filesystem::absolute(b, eb), eb);
    return !ea && !eb ? ca == cb : a == b;
}

// The file a replay spec reads ("replay:FILE"), else empty.
std::string replayed(const Options& options) {
    constexpr std::string_view kReplay = "replay:";
    const std::string& glove = options.hands.empty() ? options.glove : options.hands[0].glove;
    return glove.starts_with(kReplay) ? glove.substr(kReplay.size()) : std::string();
}

} // namespace

void checkRecordingPaths(const Options& options) {
    const std::string& frames = options.record_frames;
    if (frames.empty())
        return;
    if (!options.record_input.empty() && sameFile(options.record_input, frames))
        throw config::ConfigError("--record-input and --record-frames: \"" + options.record_input +
                                  "\" and \"" + frames +
                                  "\" are one file: each recorder needs a file of its own");
    const std::string replay = replayed(options);
    if (!replay.empty() && sameFile(replay, frames))
        throw config::ConfigError("--record-frames: \"" + frames +
                                  "\" is the recording being replayed (\"" + replay +
                                  "\"): it would be written over");
}

} // namespace handd::app
