// handlog: log handd frames live as JSON/CSV, record them, play and convert recordings.
#include <csignal>
#include <iostream>

#include <CLI/CLI.hpp>

#include "clients/flags/command_line.hpp"
#include "clients/flags/connection_flags.hpp"
#include "clients/handlog/commands.hpp"
#include "handd/client.hpp"

int main(int argc, char** argv) {
    using namespace handd::handlog;
    CLI::App app{"handlog: log the frames of a handd daemon (JSON lines or CSV)"};
    handd::client_flags::addVersionFlag(app, "handlog");
    LiveOptions live;
    bool json = false, csv = false;
    std::string read_token_file;
    handd::client_flags::addConnectionFlags(
        app, {live.connect, live.tls_cert, live.tls_key, live.tls_ca, read_token_file},
        "tcp://127.0.0.1:7464", "server.read_token_file");
    auto* json_flag = app.add_flag("--json", json, "one canonical JSON Frame per line (default)");
    app.add_flag("--csv", csv, "a header line, then one row per frame")->excludes(json_flag);
    namespace flags = handd::client_flags;
    app.add_option("--count", live.count, "stop after N frames (N >= 1)")
        ->check(flags::countAtLeastOne());
    app.add_option("--duration", live.duration_s, "stop after S seconds (0 < S <= 1e9)")
        ->check(flags::positiveNumber(1e9));
    app.add_flag("--every-frame", live.every_frame, "every frame (else the latest at each read)");
    app.add_option("--rate", live.rate_hz,
                   "frames per second wanted, > 0 (maps to a decimation; at or above the tick "
                   "rate: every tick)")
        ->check(flags::positiveNumber());
    app.add_option("--record", live.record, "write the received frames to FILE");
    const char* all_objects_help =
        "every object of the scene in each frame (JSON objects, CSV cells), kept from the "
        "object deltas; else only those that changed since the frame before (the whole scene "
        "in the first frame and after a scene change); costs the whole scene per frame";
    app.add_flag("--all-objects", live.all_objects, all_objects_help);
    std::string contents;
    app.add_option("--contents", contents,
                   "what frames carry, comma-separated: measured,corrected,sensors,objects,"
                   "openxr (default all; sequence, times and sample ages always)")
        ->check([](const std::string& text) {
            try {
                parseContents(text);
                return std::string();
            } catch (const std::invalid_argument& e) {
                return std::string(e.what());
            }
        });

    std::string play_file;
    auto* play = app.add_subcommand("play", "print a recording as JSON lines");
    play->add_option("FILE", play_file, "recording")->required();
    bool play_all = false;
    play->add_flag("--all-objects", play_all, all_objects_help);

    std::string convert_file, convert_csv;
    auto* convert = app.add_subcommand("convert", "convert a recording to CSV");
    convert->add_option("FILE", convert_file, "recording")->required();
    convert->add_option("--csv", convert_csv, "CSV file to write")->required();
    bool convert_all = false;
    convert->add_flag("--all-objects", convert_all, all_objects_help);
    app.require_subcommand(0, 1);

    if (const auto exit = handd::client_flags::parseCommandLine(app, argc, argv, "handlog"))
        return *exit;
    // A write to a closed pipe (`handlog ... | head`, live or play) is EPIPE, which each
    // command ends with exit 1 and no message, not a death by SIGPIPE (141).
    std::signal(SIGPIPE, SIG_IGN);
    try {
        if (*play)
            return runPlay(play_file, play_all);
        if (*convert)
            return runConvert(convert_file, convert_csv, convert_all);
        live.contents = parseContents(contents);
        if (!read_token_file.empty())
            live.read_token = handd::client::readTokenFile(read_token_file);
        live.format =
            csv ? Format::Csv : (json || live.record.empty() ? Format::Json : Format::None);
        return runLive(live);
    } catch (const std::exception& e) {
        std::cerr << "handlog: " << e.what() << '\n';
        return 1;
    }
}
