// Typed reads of TOML values with error messages of the form "FILE: key.path: expected ...".
#include "config/toml_read.hpp"

#include <cmath>

#include "config/config_error.hpp"
#include "os/regular_file.hpp"

namespace handd::config::tomlread {

void fail(const Where& where, std::string_view expected) {
    throw ConfigError(std::string(where.file) + ": " + where.key + ": expected " +
                      std::string(expected));
}

double number(const toml::node& node, const Where& where) {
    if (const auto* f = node.as_floating_point()) {
        if (!std::isfinite(f->get()))
            fail(where, "a finite number");
        return f->get();
    }
    if (const auto* i = node.as_integer())
        return static_cast<double>(i->get());
    fail(where, "a number");
}

double positive(const toml::node& node, const Where& where) {
    const double v = number(node, where);
    if (!(v > 0.0))
        fail(where, "a positive number");
    return v;
}

double nonNegative(const toml::node& node, const Where& where) {
    const double v = number(node, where);
    if (!(v >= 0.0))
        fail(where, "a non-negative number");
    return v;
}

std::int64_t integer(const toml::node& node, const Where& where) {
    if (const auto* i = node.as_integer())
        return i->get();
    fail(where, "an integer");
}

bool boolean(const toml::node& node, const Where& where) {
    if (const auto* b = node.as_boolean())
        return b->get();
    fail(where, "true or false");
}

std::string string(const toml::node& node, const Where& where) {
    if (const auto* s = node.as_string())
        return s->get();
    fail(where, "a string");
}

std::string fileName(const toml::node& node, const Where& where) {
    std::string name = string(node, where);
    if (name.empty())
        fail(where, "a file name (got an empty string)");
    return name;
}

toml::table parse(std::string_view text, std::string_view source_name) {
    try {
        return toml::parse(text, source_name);
    } catch (const toml::parse_error& e) {
        const auto& begin = e.source().begin;
        throw ConfigError(std::string(source_name) + ":" + std::to_string(begin.line) + ":" +
                          std::to_string(begin.column) + ": " + std::string(e.description()));
    }
}

std::string readFile(const std::string& path, const FileKind& kind) {
    try {
        return os::readRegularFile(path, kind.max_bytes, kind.name);
    } catch (const os::FileError& e) {
        throw ConfigError(e.what());
    }
}

} // namespace handd::config::tomlread
