// Typed reads of TOML values with error messages of the form "FILE: key.path: expected ...".
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

#include <toml++/toml.h>

namespace handd::config::tomlread {

// Where a value sits, for messages: the file and the dotted key path.
struct Where {
    std::string_view file;
    std::string key;
};

// The place of `key` inside `at` ("object.id"; a key at the top level is its own name).
inline Where sub(const Where& at, std::string_view key) {
    return Where{at.file, at.key.empty() ? std::string(key) : at.key + "." + std::string(key)};
}

[[noreturn]] void fail(const Where& where, std::string_view expected);

double number(const toml::node& node, const Where& where);      // integer or float
double positive(const toml::node& node, const Where& where);    // > 0
double nonNegative(const toml::node& node, const Where& where); // >= 0
std::int64_t integer(const toml::node& node, const Where& where);
bool boolean(const toml::node& node, const Where& where);
std::string string(const toml::node& node, const Where& where);
// A string naming a file: never empty, which would otherwise read as "not given" (or as the
// config file's own folder, once made relative to it).
std::string fileName(const toml::node& node, const Where& where);
template <std::size_t N> std::array<double, N> numbers(const toml::node& node, const Where& where) {
    const toml::array* array = node.as_array();
    if (!array || array->size() != N)
        fail(where, "an array of " + std::to_string(N) + " numbers");
    std::array<double, N> out{};
    for (std::size_t i = 0; i < N; ++i)
        out[i] = number((*array)[i], Where{where.file, where.key + "[" + std::to_string(i) + "]"});
    return out;
}

// A parse of a whole document, its syntax errors turned into "FILE:LINE:COL: ..." messages.
toml::table parse(std::string_view text, std::string_view source_name);

// What a file is, for messages, and how large it may be (docs/configuration.md, "File
// limits"). A limit bounds what a read and a parse cost before anything is parsed (toml++
// holds up to ~35 bytes per byte of text, a 2 MiB array of zeros 70 MB), many times what the
// largest sane file of its kind needs: a config, hand or calibration file is a few KiB.
struct FileKind {
    const char* name;
    std::uint64_t max_bytes;
};
inline constexpr FileKind kConfigFile{"config file", 256u << 10};
// 16,384 objects (model::bounds::kMaxSceneObjects) written out at length, each with a comment
// line, are 6.3 MiB.
inline constexpr FileKind kSceneFile{"scene file", 8u << 20};
inline constexpr FileKind kHandFile{"hand file", 256u << 10};
inline constexpr FileKind kCalibrationFile{"calibration file", 256u << 10};

// The whole file, read through os::RegularFile: a regular file (symlinks followed) of at most
// kind.max_bytes, else ConfigError ("FILE: not a regular file (a directory)").
std::string readFile(const std::string& path, const FileKind& kind);

} // namespace handd::config::tomlread
