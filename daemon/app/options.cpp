// handd's options: command-line flags (CLI11) over a TOML config file (toml++) over defaults.
#include "daemon/app/options.hpp"

#include <cmath>
#include <filesystem>
#include <sstream>
#include <tuple>

#include <CLI/CLI.hpp>

#include "config/config_error.hpp"
#include "config/parameter_toml.hpp"
#include "config/parameters.hpp"
#include "config/toml_read.hpp"
#include "daemon/app/driver_table.hpp"
#include "wire/endpoint.hpp"

namespace handd::app {

using config::ConfigError;
namespace tomlread = config::tomlread;
namespace {

using tomlread::Where;

// Listeners count among the descriptors kept besides clients (file_limit.hpp's 64).
constexpr std::size_t kMaxListen = 16;
constexpr double kMinRateHz = 1.0;
constexpr double kMaxRateHz = 10000.0;
// The model sizes µ's path memory for at most model::kMaxTickHz.
static_assert(kMaxRateHz <= model::kMaxTickHz);

// `where` is the flag ("--rate") or "FILE: key": the same checks serve both sources.
[[noreturn]] void bad(const std::string& where, std::string_view expected) {
    throw ConfigError(where + ": expected " + std::string(expected));
}

void checkRate(double hz, const std::string& where) {
    if (!(std::isfinite(hz) && hz >= kMinRateHz && hz <= kMaxRateHz))
        bad(where, "a tick rate in Hz, in [1, 10000]");
}

void checkEndpoint(const std::string& text, const std::string& where) {
    try {
        wire::Endpoint::parse(text);
    } catch (const std::invalid_argument& e) {
        bad(where, "tcp://HOST:PORT or unix:PATH (" + std::string(e.what()) + ")");
    }
}

// Where an endpoint binds: a TCP (or TLS) host and port, or a Unix path. Two entries binding
// the same place would have the second fail as "another server is answering there" when
// that other server is the daemon itself.
std::string bindsAt(const std::string& text) {
    const wire::Endpoint e = wire::Endpoint::parse(text);
    if (e.kind == wire::Endpoint::Unix)
        return "unix:" + std::filesystem::path(e.path).lexically_normal().string();
    return "tcp:" + e.host + ":" + std::to_string(e.port);
}

// `where(i)` names entry i ("--listen TEXT", "FILE: listen[1]"); each entry parsed already.
template <typename WhereOf>
void checkDistinct(const std::vector<std::string>& texts, const WhereOf& where) {
    for (std::size_t i = 0; i < texts.size(); ++i)
        for (std::size_t j = 0; j < i; ++j)
            if (bindsAt(texts[i]) == bindsAt(texts[j]))
                bad(where(i), "each endpoint once (" + texts[i] + " binds where " + texts[j] +
                                  " does: a duplicate)");
}

model::Mode parseMode(const std::string& text, const std::string& where) {
    const auto mode = config::modeFromName(text);
    if (!mode)
        bad(where, config::expectation(*config::findParameter("mode")) + " (got \"" + text + "\")");
    return *mode;
}

log::Level parseLogLevel(const std::string& text, const std::string& where) {
    log::Level level = log::Level::Info;
    if (!log::levelFromName(text, level))
        bad(where, "trace, debug, info, warn, error, critical or off (got \"" + text + "\")");
    return level;
}

log::Target parseLogTarget(const std::string& text, const std::string& where) {
    log::Target target = log::Target::Auto;
    if (!log::targetFromName(text, target))
        bad(where, "auto, journal or stderr (got \"" + text + "\")");
    return target;
}

// [model]: every key is a row of the parameter table (config/parameters.hpp).
void applyModelTable(const toml::table& table, std::string_view file, Options& o) {
    for (const auto& [key, node] : table) {
        const std::string k(key.str());
        const Where at{file, "model." + k};
        const config::ParameterSpec* spec = config::findParameter("model", k);
        if (!spec)
            tomlread::fail(at, "no such key (known: " + config::parameterKeys("model") + ")");
        config::readParameter(*spec, node, at, o.params);
        if (spec->id == v1::PARAMETER_MU_MAX)
            o.mu_max = o.params.mu_max;
    }
}

// [server]: limits and authorisation of the socket server. Each limit is bounded, its default
// the one in ServerConfig (docs/configuration.md lists them). Each key is read and written
// through these tables, which serverKeyValues() walks too: a key added here is one a reload
// compares, so it cannot be left out of the "needs a restart" report.
struct ServerKey {
    const char* name;
    std::int64_t lo, hi;
    void (*apply)(Options&, std::int64_t);
    std::int64_t (*read)(const Options&);
};

template <auto Field>
constexpr ServerKey sizeKey(const char* name, std::int64_t lo, std::int64_t hi) {
    return {name, lo, hi,
            [](Options& o, std::int64_t v) { o.server.*Field = static_cast<std::size_t>(v); },
            [](const Options& o) { return static_cast<std::int64_t>(o.server.*Field); }};
}
template <auto Field>
constexpr ServerKey msKey(const char* name, std::int64_t lo, std::int64_t hi) {
    return {name, lo, hi,
            [](Options& o, std::int64_t v) { o.server.*Field = std::chrono::milliseconds(v); },
            [](const Options& o) { return static_cast<std::int64_t>((o.server.*Field).count()); }};
}
template <auto Field>
constexpr ServerKey intKey(const char* name, std::int64_t lo, std::int64_t hi) {
    return {name, lo, hi, [](Options& o, std::int64_t v) { o.server.*Field = static_cast<int>(v); },
            [](const Options& o) { return static_cast<std::int64_t>(o.server.*Field); }};
}

using SC = server::ServerConfig;
const ServerKey kServerKeys[] = {
    msKey<&SC::write_timeout>("write_timeout_ms", 10, 600'000),
    msKey<&SC::latest_unread_timeout>("latest_unread_timeout_ms", 1000, 3'600'000),
    sizeKey<&SC::send_buffer_bytes>("send_buffer_bytes", 0, 64 << 20),
    sizeKey<&SC::every_frame_queue>("every_frame_queue", 1, 1'000'000),
    sizeKey<&SC::max_clients>("max_clients", 1, 100'000),
    sizeKey<&SC::max_tcp_clients>("max_tcp_clients", 0, 100'000),
    sizeKey<&SC::max_unix_clients>("max_unix_clients", 1, 100'000),
    sizeKey<&SC::own_uid_reserved>("own_uid_reserved", 0, 1'000),
    sizeKey<&SC::max_clients_per_peer>("max_clients_per_peer", 1, 100'000),
    sizeKey<&SC::max_message_bytes>("max_message_bytes", 1024, 16 << 20),
    sizeKey<&SC::max_control_message_bytes>("max_control_message_bytes", 1024, 64 << 20),
    sizeKey<&SC::session_queue_bytes>("session_queue_bytes", 64 << 10, std::int64_t{1} << 30),
    sizeKey<&SC::queued_bytes_budget>("queued_bytes_budget", 1 << 20, std::int64_t{16} << 30),
    msKey<&SC::slow_consumer_timeout>("slow_consumer_timeout_ms", 100, 600'000),
    msKey<&SC::handshake_timeout>("handshake_timeout_ms", 50, 600'000),
    msKey<&SC::partial_message_timeout>("partial_message_timeout_ms", 50, 600'000),
    intKey<&SC::auth_failures_free>("auth_failures_free", 0, 1'000),
    msKey<&SC::auth_backoff>("auth_backoff_ms", 0, 60'000),
    sizeKey<&SC::max_queued_pongs>("max_queued_pongs", 1, 4'096),
    {"io_threads", 0, 64, [](Options& o, std::int64_t v) { o.io_threads = v; },
     [](const Options& o) { return o.io_threads; }},
    intKey<&SC::io_realtime_priority>("io_realtime_priority", 0, 99),
};

// The paths (relative to the config file's folder) and the booleans of [server]. `field`
// gives the member to write; read through a const_cast, it is only read.
struct ServerPathKey {
    const char* name;
    std::string& (*field)(Options&);
};
const ServerPathKey kServerPaths[] = {
    {"auth_token_file", [](Options& o) -> std::string& { return o.auth_token_file; }},
    {"read_token_file", [](Options& o) -> std::string& { return o.read_token_file; }},
    {"tls_cert", [](Options& o) -> std::string& { return o.server.tls_cert_file; }},
    {"tls_key", [](Options& o) -> std::string& { return o.server.tls_key_file; }},
    {"tls_client_ca", [](Options& o) -> std::string& { return o.server.tls_client_ca_file; }},
};
struct ServerFlagKey {
    const char* name;
    bool& (*field)(Options&);
};
const ServerFlagKey kServerFlags[] = {
    {"require_read_token", [](Options& o) -> bool& { return o.server.require_read_token; }},
    {"io_uring", [](Options& o) -> bool& { return o.server.io_uring; }},
};

std::string serverKeyNames() {
    std::string out;
    for (const std::string& name : serverKeys())
        out += (out.empty() ? "" : ", ") + name;
    return out;
}

void applyServerTable(const toml::table& table, const std::string& file, Options& o) {
    for (const auto& [key, node] : table) {
        const std::string k(key.str());
        const Where at{file, "server." + k};
        bool done = false;
        for (const auto& p : kServerPaths)
            if (k == p.name) {
                std::filesystem::path path = tomlread::fileName(node, at);
                if (path.is_relative())
                    path = std::filesystem::path(file).parent_path() / path;
                p.field(o) = path.string();
                done = true;
            }
        for (const auto& f : kServerFlags)
            if (k == f.name) {
                f.field(o) = tomlread::boolean(node, at);
                done = true;
            }
        if (done)
            continue;
        const ServerKey* spec = nullptr;
        for (const auto& candidate : kServerKeys)
            if (k == candidate.name)
                spec = &candidate;
        if (!spec)
            tomlread::fail(at, "no such key (known: " + serverKeyNames() + ")");
        const std::int64_t v = tomlread::integer(node, at);
        if (v < spec->lo || v > spec->hi)
            tomlread::fail(at, "an integer in " + std::to_string(spec->lo) + ".." +
                                   std::to_string(spec->hi));
        spec->apply(o, v);
        if (k == "io_realtime_priority")
            o.io_realtime_priority_origin = file + ": server.io_realtime_priority";
    }
}

// The single-hand keys mean one hand; beside [[hand]] tables they would say which hand
// they belong to no better than a guess.
void refuseSingleHandKeys(const toml::table& doc, const std::string& file) {
    auto refuse = [&](const std::string& key, const std::string& per_hand) {
        tomlread::fail({file, key}, "no single-hand key beside [[hand]] tables (give it in each "
                                    "hand's table, as hand[0]." +
                                        per_hand + ")");
    };
    for (const char* key : {"glove", "calibration"})
        if (doc.contains(key))
            refuse(key, key);
    if (const toml::node* tracker = doc.get("tracker")) {
        if (!tracker->is_table())
            refuse("tracker", "tracker");
        for (const char* key : {"spec", "tracker_from_wrist"})
            if (tracker->as_table()->contains(key))
                refuse(std::string("tracker.") + key,
                       key == std::string("spec") ? "tracker" : "tracker_from_wrist");
    }
}

} // namespace

void applyConfigText(std::string_view text, std::string_view source_name, Options& o) {
    const toml::table doc = tomlread::parse(text, source_name);
    const std::string file(source_name);
    auto origin = [&](std::string_view key) { return file + ": " + std::string(key); };
    for (const auto& [key, node] : doc) {
        const std::string k(key.str());
        const Where at{file, k};
        if (k == "listen") {
            const toml::array* array = node.as_array();
            if (!array)
                tomlread::fail(at, "an array of endpoint strings");
            if (array->size() > kMaxListen)
                tomlread::fail(at, "at most " + std::to_string(kMaxListen) + " endpoints (got " +
                                       std::to_string(array->size()) + ")");
            // Empty would mean the defaults (TCP 7464 among them), which a config that
            // names its endpoints most likely means to avoid.
            if (array->empty())
                tomlread::fail(at, "at least one endpoint (leave the key out for the defaults)");
            o.listen.clear();
            for (std::size_t i = 0; i < array->size(); ++i) {
                const Where item{file, "listen[" + std::to_string(i) + "]"};
                const std::string text_i = tomlread::string((*array)[i], item);
                checkEndpoint(text_i, file + ": " + item.key);
                o.listen.push_back(text_i);
            }
            checkDistinct(o.listen, [&](std::size_t i) {
                return file + ": listen[" + std::to_string(i) + "]";
            });
            o.listen_origin = origin("listen");
        } else if (k == "rate") {
            o.rate_hz = tomlread::number(node, at);
            checkRate(o.rate_hz, origin(k));
        } else if (k == "glove") {
            o.glove = tomlread::string(node, at);
            o.glove_origin = origin(k);
        } else if (k == "tracker" && !node.is_table()) {
            o.tracker = tomlread::string(node, at);
            o.tracker_origin = origin(k);
        } else if (k == "scene") {
            // Relative to the config file, so a config and its scene move together.
            std::filesystem::path scene = tomlread::fileName(node, at);
            if (scene.is_relative())
                scene = std::filesystem::path(file).parent_path() / scene;
            o.scene = scene.string();
            o.scene_origin = origin(k);
        } else if (k == "realtime_priority") {
            o.realtime_priority = tomlread::integer(node, at);
            if (o.realtime_priority < 0 || o.realtime_priority > 99)
                tomlread::fail(at, "an integer in 0..99 (0: normal scheduling)");
        } else if (k == "hand" && node.is_array()) {
            o.hands = readHandTables(node, file);
        } else if (k == "hand" || k == "calibration") {
            std::filesystem::path path = tomlread::fileName(node, at);
            if (path.is_relative())
                path = std::filesystem::path(file).parent_path() / path;
            (k == "hand" ? o.hand_file : o.calibration_file) = path.string();
        } else if (k == "server") {
            const toml::table* table = node.as_table();
            if (!table)
                tomlread::fail(at, "a table ([server])");
            applyServerTable(*table, file, o);
        } else if (k == "mode") {
            o.params.mode = parseMode(tomlread::string(node, at), origin(k));
        } else if (k == "record_input") {
            o.record_input = tomlread::fileName(node, at);
        } else if (k == "log_level") {
            o.log_level = parseLogLevel(tomlread::string(node, at), origin(k));
        } else if (k == "log_target") {
            o.log_target = parseLogTarget(tomlread::string(node, at), origin(k));
        } else if (k == "model") {
            const toml::table* table = node.as_table();
            if (!table)
                tomlread::fail(at, "a table ([model])");
            applyModelTable(*table, file, o);
        } else if (k == "tracker" && node.is_table()) {
            applyTrackerTable(*node.as_table(), file, o.tracker_placement, o.params);
            if (o.tracker_placement.spec) {
                o.tracker = *o.tracker_placement.spec;
                o.tracker_origin = origin("tracker.spec");
            }
        } else {
            tomlread::fail(at,
                           "no such key (known: listen, rate, realtime_priority, glove, tracker, "
                           "scene, hand, calibration, mode, record_input, log_level, log_target, "
                           "[model], [server], [tracker], [[hand]])");
        }
    }
    if (!o.hands.empty())
        refuseSingleHandKeys(doc, file);
    // Both name the one parameter; two that differ would make which one counts a rule to know.
    // The same value twice, which a config written for either form may have, is no conflict.
    if (const toml::table* model = doc["model"].as_table();
        doc.contains("mode") && model && model->contains("mode") &&
        doc["mode"].value<std::string>() != (*model)["mode"].value<std::string>())
        tomlread::fail({file, "model.mode"}, "the mode given once (the top-level mode gives "
                                             "another: keep one of them)");
}

void applyConfigFile(const std::string& path, Options& options) {
    applyConfigText(tomlread::readFile(path, tomlread::kConfigFile), path, options);
    options.config_file = path;
}

std::vector<std::string> serverKeys() {
    std::vector<std::string> out;
    for (const auto& p : kServerPaths)
        out.emplace_back(p.name);
    for (const auto& f : kServerFlags)
        out.emplace_back(f.name);
    for (const auto& k : kServerKeys)
        out.emplace_back(k.name);
    return out;
}

std::vector<std::pair<std::string, std::string>> serverKeyValues(const Options& o) {
    std::vector<std::pair<std::string, std::string>> out;
    auto& readable = const_cast<Options&>(o); // the fields are only read
    for (const auto& p : kServerPaths)
        out.emplace_back(p.name, p.field(readable));
    for (const auto& f : kServerFlags)
        out.emplace_back(f.name, f.field(readable) ? "true" : "false");
    for (const auto& k : kServerKeys)
        out.emplace_back(k.name, std::to_string(k.read(o)));
    return out;
}

namespace {

// The command line as given: each value, and whether it was given at all (count()).
struct Flags {
    std::string config_file, glove, tracker, scene, mode, record_input, record_frames;
    std::string hand, calibration, token_file, log_level, log_target;
    std::uint64_t fail_after_ticks = 0;
    std::int64_t reload_read_delay_ms = 0;
    std::vector<std::string> listen;
    double rate = 0.0, duration = 0.0;
    int rt_priority = 0;
    bool status = false;
    CLI::Option *config_opt, *listen_opt, *rate_opt, *glove_opt, *tracker_opt, *scene_opt, *rt_opt,
        *hand_opt, *calibration_opt, *token_opt, *mode_opt, *record_opt, *duration_opt,
        *log_level_opt, *log_target_opt;
};

void defineFlags(CLI::App& app, Flags& f) {
    f.config_opt =
        app.add_option("--config", f.config_file, "TOML config file (flags override it)");
    f.listen_opt = app.add_option("--listen", f.listen,
                                  "endpoint tcp://HOST:PORT or unix:PATH (repeatable); "
                                  "default tcp://127.0.0.1:7464 and the runtime-dir socket");
    f.rate_opt = app.add_option("--rate", f.rate, "model tick rate in Hz (default 1000)");
    f.glove_opt = app.add_option("--glove", f.glove,
                                 "glove: sim, sim:SCENARIO, replay:FILE or a device (below)");
    f.tracker_opt = app.add_option("--tracker", f.tracker,
                                   "tracker: sim, sim:SCENARIO, replay:FILE or a device (below)");
    f.scene_opt = app.add_option("--scene", f.scene, "scene file (default: the scenario's)");
    f.rt_opt = app.add_option("--realtime-priority", f.rt_priority,
                              "SCHED_FIFO priority of the loop thread, 0 for none (default 20)");
    f.hand_opt = app.add_option("--hand", f.hand, "hand geometry file (TOML)");
    f.calibration_opt =
        app.add_option("--calibration", f.calibration, "glove calibration file (TOML)");
    f.token_opt = app.add_option("--auth-token-file", f.token_file,
                                 "file whose first line is the control token");
    f.mode_opt = app.add_option("--mode", f.mode, "contact, grasp or coupled (default coupled)");
    f.record_opt = app.add_option("--record-input", f.record_input,
                                  "record every device sample and tick to FILE");
    app.add_option("--record-frames", f.record_frames)->group("");               // test aid
    app.add_option("--fail-after-ticks", f.fail_after_ticks)->group("");         // test aid
    app.add_option("--reload-read-delay-ms", f.reload_read_delay_ms)->group(""); // test aid
    app.add_flag("--status", f.status, "print a one-line status every second to stderr");
    f.duration_opt = app.add_option("--duration", f.duration, "exit after S seconds");
    f.log_level_opt =
        app.add_option("--log-level", f.log_level,
                       "trace, debug, info, warn, error, critical, off (default info)");
    f.log_target_opt = app.add_option("--log-target", f.log_target,
                                      "journal, stderr, or auto: the journal when stderr is its "
                                      "stream (default)");
}

// A file flag given with an empty value (`--config "$CFG"` with CFG unset) would read as not
// given at all, and the daemon would run on its defaults without a word.
void refuseEmptyFileFlags(const Flags& f) {
    for (const auto& [opt, name, value] : {std::tuple{f.config_opt, "--config", &f.config_file},
                                           {f.scene_opt, "--scene", &f.scene},
                                           {f.hand_opt, "--hand", &f.hand},
                                           {f.calibration_opt, "--calibration", &f.calibration},
                                           {f.token_opt, "--auth-token-file", &f.token_file},
                                           {f.record_opt, "--record-input", &f.record_input}})
        if (opt->count() && value->empty())
            bad(name, "a file name (got an empty value)");
}

// Flags given on the command line override the config file, key by key.
void applyFlags(const Flags& f, Options& options) {
    if (f.listen_opt->count()) {
        if (f.listen.size() > kMaxListen)
            bad("--listen", "at most " + std::to_string(kMaxListen) + " endpoints (got " +
                                std::to_string(f.listen.size()) + ")");
        for (const auto& text : f.listen)
            checkEndpoint(text, "--listen " + text);
        checkDistinct(f.listen, [&](std::size_t i) { return "--listen " + f.listen[i]; });
        options.listen = f.listen;
        options.listen_origin = "--listen";
    }
    if (f.rate_opt->count()) {
        checkRate(f.rate, "--rate");
        options.rate_hz = f.rate;
    }
    if (!options.hands.empty())
        for (const auto& [opt, name, key] : {std::tuple{f.glove_opt, "--glove", "glove"},
                                             {f.tracker_opt, "--tracker", "tracker"},
                                             {f.hand_opt, "--hand", "hand"},
                                             {f.calibration_opt, "--calibration", "calibration"}})
            if (opt->count())
                bad(name, std::string("no single-hand flag beside the [[hand]] tables of ") +
                              options.config_file + " (give it in each hand's table, as hand[0]." +
                              key + ")");
    if (f.glove_opt->count()) {
        options.glove = f.glove;
        options.glove_origin = "--glove";
    }
    if (f.tracker_opt->count()) {
        options.tracker = f.tracker;
        options.tracker_origin = "--tracker";
    }
    if (f.scene_opt->count()) {
        options.scene = f.scene;
        options.scene_origin = "--scene";
    }
    if (f.rt_opt->count()) {
        if (f.rt_priority < 0 || f.rt_priority > 99)
            bad("--realtime-priority", "an integer in 0..99 (0: normal scheduling)");
        options.realtime_priority = f.rt_priority;
    }
    if (f.hand_opt->count())
        options.hand_file = f.hand;
    if (f.calibration_opt->count())
        options.calibration_file = f.calibration;
    if (f.token_opt->count()) {
        options.auth_token_file = f.token_file;
        options.auth_token_file_origin = "--auth-token-file";
    }
    if (f.mode_opt->count())
        options.params.mode = parseMode(f.mode, "--mode");
    if (f.record_opt->count())
        options.record_input = f.record_input;
    if (f.duration_opt->count()) {
        // Bounded so that the deadline in nanoseconds cannot overflow.
        if (!(std::isfinite(f.duration) && f.duration > 0.0 && f.duration <= 1e9))
            bad("--duration", "a number of seconds in (0, 1e9]");
        options.duration_s = f.duration;
    }
    if (f.log_level_opt->count())
        options.log_level = parseLogLevel(f.log_level, "--log-level");
    if (f.log_target_opt->count())
        options.log_target = parseLogTarget(f.log_target, "--log-target");
    options.record_frames = f.record_frames;
    options.fail_after_ticks = f.fail_after_ticks;
    options.reload_read_delay_ms = f.reload_read_delay_ms;
    options.status = f.status;
}

} // namespace

ParseOutcome parseOptions(int argc, const char* const* argv, const std::string& version) {
    CLI::App app{"handd: virtual contact model daemon for a data glove and a 6-DoF tracker"};
    app.set_version_flag("--version", "handd " + version);
    app.footer(deviceSpecHelp());
    Flags flags;
    defineFlags(app, flags);
    ParseOutcome out;
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        std::ostringstream o, err;
        const int code = app.exit(e, o, err);
        out.exit_code = code == 0 ? 0 : kUsageExit;
        out.output = code == 0 ? o.str() : err.str();
        out.to_stderr = code != 0;
        return out;
    }
    try {
        refuseEmptyFileFlags(flags);
        Options options;
        if (!flags.config_file.empty())
            applyConfigFile(flags.config_file, options);
        applyFlags(flags, options);
        out.options = std::move(options);
    } catch (const ConfigError& e) {
        out.exit_code = kUsageExit;
        out.output = std::string("handd: ") + e.what() + "\n";
        out.to_stderr = true;
    }
    return out;
}

} // namespace handd::app
