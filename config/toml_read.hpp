// Typed reads of TOML values with error messages of the form "FILE: key.path: expected ...".
#pragma once

#include <array>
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
toml::table parseFile(const std::string& path);
std::string readFile(const std::string& path); // ConfigError when unreadable

} // namespace handd::config::tomlread
