// handd's options: command-line flags (CLI11) over a TOML config file (toml++) over defaults.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "daemon/app/hand_options.hpp"
#include "daemon/app/tracker_options.hpp"
#include "daemon/log/log.hpp"
#include "daemon/server/server_config.hpp"
#include "model/params.hpp"

namespace handd::app {

// Every field says where its value came from, so a later error (an unknown driver, an
// unreadable scene) can still name the flag or the file and key.
struct Options {
    std::string config_file;         // empty: none
    std::vector<std::string> listen; // endpoints as text; empty: the defaults
    std::string listen_origin = "--listen";
    double rate_hz = 1000.0;
    std::int64_t realtime_priority = 20; // SCHED_FIFO priority of the loop; 0: off
    std::string glove = "sim";
    std::string glove_origin = "--glove";
    std::string tracker = "sim";
    std::string tracker_origin = "--tracker";
    std::string scene; // empty: the sim scenario's built-in scene
    std::string scene_origin = "--scene";
    std::string hand_file;        // empty: the default hand (docs/model-hand.md)
    std::string calibration_file; // empty: the glove layout's default calibration
    // [[hand]] tables, each hand's devices and files; empty: the single-hand form above
    // (glove, tracker, hand_file, calibration_file, [tracker]). handsOf() gives either.
    std::vector<HandOptions> hands;
    std::string record_input;
    // [server]
    std::string auth_token_file;        // empty: control only from same-user Unix-socket peers
    std::string auth_token_file_origin; // "--auth-token-file"; empty: the config file's key
    std::string read_token_file;        // empty: streaming needs no token
    // The server's limits, its own defaults unless the config file says otherwise (its
    // listen endpoints and token are filled in at start from the fields here).
    server::ServerConfig server;
    std::int64_t io_threads = 0; // 0..64; 0: half the cores, at most 4
    // "FILE: server.io_realtime_priority" when the config sets it; empty: the default
    std::string io_realtime_priority_origin;
    std::string record_frames;             // test aid, hidden flag
    std::uint64_t fail_after_ticks = 0;    // test aid, hidden flag: the loop throws at this tick
    std::int64_t reload_read_delay_ms = 0; // test aid, hidden flag: a reload's read hangs this long
    bool status = false;
    log::Level log_level = log::Level::Info; // reloadable
    log::Target log_target = log::Target::Auto;
    double duration_s = 0.0;          // 0: until a signal
    TrackerOptions tracker_placement; // [tracker]
    model::Params params;             // mode and the [model] table
    std::optional<double> mu_max;     // [model] mu_max: objects' friction
};

// What parseOptions decided: run with options, or exit now with a code after printing
// `output` (help and version to stdout, errors to stderr).
struct ParseOutcome {
    std::optional<Options> options;
    int exit_code = 0;
    std::string output;
    bool to_stderr = false;
};

// Exit code for usage and config errors.
inline constexpr int kUsageExit = 2;

ParseOutcome parseOptions(int argc, const char* const* argv, const std::string& version);

// The config file's keys applied over `options`; throws ConfigError "FILE: key: expected ...".
void applyConfigFile(const std::string& path, Options& options);
void applyConfigText(std::string_view text, std::string_view source_name, Options& options);

// Every key of the [server] table, as the config file spells it.
std::vector<std::string> serverKeys();
// Each of them with its value in `options` as text, read through the parser's own tables: a
// reload compares these (reload.cpp), so no [server] key can change unreported.
std::vector<std::pair<std::string, std::string>> serverKeyValues(const Options& options);

} // namespace handd::app
