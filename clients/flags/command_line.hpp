// What every command-line client does with its command line the daemon's way: --version, exit
// status 2 on any usage error, an unknown command named, and range checks worded alike.
#pragma once

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>

#include <CLI/CLI.hpp>

#include "wire/endpoint.hpp"

namespace handd::client_flags {

// A bad command line, as handd exits on one (daemon/app/options.cpp): CLI11's own codes
// (104-109) would make every client's usage errors differ from each other and from its own.
inline constexpr int kUsageExit = 2;

// --version: "handctl 0.1.0", the version of the tree the client comes from, which is the
// daemon's (CMakeLists.txt's project version, as `handd --version` prints it).
inline void addVersionFlag(CLI::App& app, const std::string& program) {
    app.set_version_flag("--version", program + " " + HANDD_CLIENT_VERSION,
                         "print the version and exit");
}

// Prints what CLI11 says of `e` (--help and --version on stdout, the rest on stderr) and
// returns the exit status: 0 for --help and --version, kUsageExit for a usage error.
inline int usageExit(CLI::App& app, const CLI::Error& e) {
    return app.exit(e) == 0 ? 0 : kUsageExit;
}

namespace detail {

// "handctl scene": the command a user typed, from the app (`program`) down to `sub`.
inline std::string commandName(const CLI::App* sub, const std::string& program) {
    std::string name;
    for (const CLI::App* a = sub; a->get_parent() != nullptr; a = a->get_parent())
        name = a->get_name() + (name.empty() ? "" : " " + name);
    return name.empty() ? program : program + " " + name;
}

// The deepest subcommand given on the command line (the app itself when none was).
inline const CLI::App* deepestParsed(const CLI::App& app) {
    const CLI::App* at = &app;
    for (;;) {
        const auto subs = at->get_subcommands();
        if (subs.empty())
            return at;
        at = subs.front();
    }
}

// CLI11 says only "A subcommand is required" of `handctl bogus`: a word where a command goes,
// left over, is named as the unknown command it is, with the known ones.
inline bool reportUnknownCommand(const CLI::App& app, const CLI::ParseError& e,
                                 const std::string& program) {
    if (dynamic_cast<const CLI::RequiredError*>(&e) == nullptr)
        return false;
    const CLI::App* at = deepestParsed(app);
    const auto left = at->remaining();
    const auto commands = at->get_subcommands([](const CLI::App*) { return true; });
    if (left.empty() || commands.empty() || left.front().rfind('-', 0) == 0)
        return false;
    std::string known;
    for (const CLI::App* c : commands)
        known += (known.empty() ? "" : ", ") + c->get_name();
    std::cerr << commandName(at, program) << ": unknown command '" << left.front()
              << "' (known: " << known << ")\nRun with --help for more information.\n";
    return true;
}

} // namespace detail

// app.parse() the clients' way; `program` ("handctl") names it in messages. nullopt: go on;
// else the exit status (0 after --help or --version, kUsageExit after a usage error, its
// message printed).
inline std::optional<int> parseCommandLine(CLI::App& app, int argc, const char* const* argv,
                                           const std::string& program) {
    try {
        app.parse(argc, argv);
        return std::nullopt;
    } catch (const CLI::ParseError& e) {
        if (detail::reportUnknownCommand(app, e, program))
            return kUsageExit;
        return usageExit(app, e);
    }
}

namespace detail {

// The whole of `text` as a double; nullopt when any of it is not (from_chars: no locale, no
// leading blanks, "nan" and "inf" read as such and refused by the checks that use it).
inline std::optional<double> number(std::string_view text) {
    double v = 0.0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
    if (ec != std::errc() || end != text.data() + text.size())
        return std::nullopt;
    return v;
}

// "1e9", "100", "0.5": a bound as the docs write it (iostreams would say "1e+09").
inline std::string boundText(double v) {
    std::ostringstream o;
    o << v;
    std::string text = o.str();
    for (const char* exp : {"e+0", "e+"})
        if (const auto at = text.find(exp); at != std::string::npos)
            text.replace(at, std::string_view(exp).size(), "e");
    return text;
}

} // namespace detail

// A finite number > 0 (a rate), at most `max` when one is given (seconds: 1e9 keeps a
// deadline in nanoseconds from overflowing, as handd's --duration). CLI::PositiveNumber lets
// NaN through, and "0" or "-1" of a rate or a duration would quietly mean "no limit".
inline CLI::Validator positiveNumber(std::optional<double> max = std::nullopt) {
    const std::string expected = max ? "a number in (0, " + detail::boundText(*max) + "]"
                                     : std::string("a finite number > 0");
    return CLI::Validator(
        [max, expected](std::string& text) -> std::string {
            const auto v = detail::number(text);
            if (v && std::isfinite(*v) && *v > 0.0 && (!max || *v <= *max))
                return {};
            return "expected " + expected + ", got " + text;
        },
        "NUMBER > 0");
}

// A whole number >= 1 (a count: "0" would quietly mean "no limit", and "-1" of an unsigned
// flag would wrap to the largest count).
inline CLI::Validator countAtLeastOne() {
    return CLI::Validator(
        [](std::string& text) -> std::string {
            unsigned long long v = 0;
            const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
            if (ec == std::errc() && end == text.data() + text.size() && v >= 1)
                return {};
            return "expected a whole number >= 1, got " + text;
        },
        "N >= 1");
}

// An integer in [lo, hi], the whole text (no sign for a count that cannot be negative: "-1"
// of an unsigned flag would wrap to the largest count).
inline CLI::Validator integerIn(long long lo, long long hi) {
    return CLI::Validator(
        [lo, hi](std::string& text) -> std::string {
            long long v = 0;
            const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
            if (ec == std::errc() && end == text.data() + text.size() && v >= lo && v <= hi)
                return {};
            return "expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                   "], got " + text;
        },
        "INT in [" + std::to_string(lo) + " - " + std::to_string(hi) + "]");
}

// A daemon endpoint that can parse, checked at start: a client that retries a daemon that is
// down would otherwise retry a value that can never connect, forever. Empty: the default.
// Returns why not, empty when it is one.
inline std::string endpointProblem(const std::string& endpoint) {
    if (endpoint.empty())
        return {};
    try {
        (void)wire::Endpoint::parse(endpoint);
        return {};
    } catch (const std::invalid_argument& e) {
        return e.what();
    }
}

} // namespace handd::client_flags
