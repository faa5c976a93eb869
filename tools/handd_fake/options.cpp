// handd-fake's flags (CLI11), each documented in --help.
#include "tools/handd_fake/options.hpp"

#include <cstdio>

#include <CLI/CLI.hpp>

namespace handd::fake {
namespace {

constexpr const char* kDescription =
    "handd-fake: emulated serial gloves and trackers on ptys, like gpsd's gpsfake.\n"
    "Prints one line per device, \"NAME PATH\" (e.g. \"cyberglove /tmp/handd-fake-42/"
    "cyberglove\"), then serves until killed. PATH is a symlink to the device's /dev/pts/N: "
    "an unplug closes the pty and removes the link, a replug makes a new pty and points the "
    "same link at it, so a driver reopens the same path. Give the path to handd, e.g. "
    "--glove cyberglove:PATH --tracker flock:PATH.\n"
    "With --control, stdin takes lines: \"NAME set CH VALUE\" (gloves: hold a raw value), "
    "\"NAME pose INDEX x y z qw qx qy qz\" (trackers: hold a pose, metres), \"NAME error "
    "s|g\" (cyberglove: next record has e s / e g), \"NAME hand left|right\" (cyberglove: "
    "the handedness it reports), \"NAME error CODE\" (flock: O 10), "
    "\"NAME status STATION LETTER|_\" (fastrak), \"garbage NAME N\", \"unplug NAME\", "
    "\"replug NAME\", \"quit\". End of stdin ends handd-fake.";

// What the flags write before it goes into FakeOptions: device counts (0: not given), the
// motions by name, the captures as NAME=FILE.
struct Given {
    int cyberglove = 0, fivedt = 0, flock = 0, fastrak = 0;
    std::string glove_motion = "sine", tracker_motion = "circle";
    std::vector<std::string> captures;
};

void addDevices(CLI::App& app, FakeOptions& o, Given& g) {
    app.add_flag("--cyberglove{22}", g.cyberglove, "a CyberGlove of 18 or 22 sensors (default 22)")
        ->check(CLI::IsMember({18, 22}));
    app.add_option("--cybergloves", o.cybergloves,
                   "this many CyberGloves (implies --cyberglove), each on its own pty: "
                   "cyberglove, cyberglove2, ... (default 1)")
        ->check(CLI::Range(1, 4));
    app.add_flag("--5dt{5}", g.fivedt, "a 5DT Data Glove 5 or 16 (default 5)")
        ->check(CLI::IsMember({5, 16}));
    app.add_flag("--5dt-tenbytes", o.fivedt_ten_bytes,
                 "Data Glove 5 records carry a tenth byte 0x55");
    app.add_flag("--flock{1}", g.flock, "a Flock of Birds with this many receivers on the FBB")
        ->check(CLI::Range(1, 14));
    app.add_flag("--flock-ert", o.flock_ert,
                 "the flock has an extended-range controller: FBB unit 1, the receivers after it");
    app.add_flag("--flock-asleep", o.flock_asleep,
                 "the flock powers on asleep (as G left it): no records until F");
    app.add_flag("--fastrak{1}", g.fastrak, "a Fastrak with this many stations")
        ->check(CLI::Range(1, 4));
    app.add_flag("--left", o.left, "gloves report a left hand");
    app.add_option("--rate", o.rate_hz,
                   "records per second of every device (default: each "
                   "device's own: CyberGlove its 't' period, 5DT 60, Flock "
                   "100, Fastrak 120 / stations)")
        ->check(CLI::Range(1.0, 1000.0));
}

void addMotion(CLI::App& app, FakeOptions& o, Given& g) {
    app.add_option("--glove-motion", g.glove_motion, "sine, steps (one channel at a time) or still")
        ->check(CLI::IsMember({"sine", "steps", "still"}));
    app.add_option("--channels", o.motion.moving, "the glove channels that move (default all)")
        ->delimiter(',');
    app.add_option("--tracker-motion", g.tracker_motion, "circle or still")
        ->check(CLI::IsMember({"circle", "still"}));
    app.add_option("--period", o.motion.period_s, "seconds of one sine / circle (default 4)")
        ->check(CLI::PositiveNumber);
    app.add_option("--step", o.motion.step_s, "seconds between steps (default 0.5)")
        ->check(CLI::PositiveNumber);
    app.add_option("--capture", g.captures,
                   "NAME=FILE: NAME streams FILE's bytes (a capture, see tests/data) in a loop "
                   "instead of its motion, once its driver has started it (repeatable)")
        ->check([](const std::string& v) {
            return v.find('=') == std::string::npos ? std::string("expected NAME=FILE") : "";
        });
}

void addFaultsAndRun(CLI::App& app, FakeOptions& o) {
    app.add_option("--garbage", o.garbage_every_s,
                   "every S seconds, random bytes between two records")
        ->check(CLI::PositiveNumber);
    app.add_option("--garbage-bytes", o.garbage_bytes, "bytes of each garbage burst (24)")
        ->check(CLI::Range(1, 4096));
    app.add_option("--seed", o.seed, "seed of the garbage bytes (1)");
    app.add_option("--unplug-after", o.unplug_after_s, "close the ptys S seconds after start")
        ->check(CLI::PositiveNumber);
    app.add_option("--replug-after", o.replug_after_s,
                   "reopen them S seconds after the unplug, at the same paths")
        ->check(CLI::PositiveNumber);
    app.add_option("--fault-device", o.fault_devices,
                   "only this device gets --garbage / unplug faults (repeatable; default all)");
    app.add_option("--dir", o.dir,
                   "folder of the device links (default /tmp/handd-fake-PID); one it had to "
                   "make is removed at exit");
    app.add_flag("--control", o.control, "read control lines from stdin (see above)");
    app.add_option("--duration", o.duration_s, "exit after S seconds")->check(CLI::PositiveNumber);
}

void addCaptureWriting(CLI::App& app, FakeOptions& o) {
    app.add_option("--write-capture", o.write_capture,
                   "write a capture of device NAME (cyberglove, 5dt, flock, fastrak) offline to "
                   "--out, and its expected decoder output to --expected, then exit")
        ->check(CLI::IsMember({"cyberglove", "5dt", "flock", "fastrak"}));
    app.add_option("--out", o.out_path, "capture file to write");
    app.add_option("--expected", o.expected_path, "expected-output file to write");
    app.add_option("--records", o.records, "records in the capture (40)")
        ->check(CLI::Range(1, 100000));
    app.add_option("--garbage-records", o.garbage_records,
                   "capture: garbage before every Kth record")
        ->check(CLI::NonNegativeNumber);
    app.add_option("--error-at", o.error_at, "capture (cyberglove): record K carries e s");
    app.add_flag("--timestamp", o.timestamp, "capture (cyberglove): time stamp on ('D 1')");
    app.add_flag("--status", o.status, "capture (cyberglove): status byte on ('U 1')");
    app.add_option("--format", o.format, "capture: flock quaternion|angles, fastrak binary|ascii")
        ->check(CLI::IsMember({"quaternion", "angles", "binary", "ascii"}));
}

} // namespace

std::optional<int> parseOptions(int argc, char** argv, FakeOptions& o) {
    CLI::App app{kDescription, "handd-fake"};
    Given g;
    addDevices(app, o, g);
    addMotion(app, o, g);
    addFaultsAndRun(app, o);
    addCaptureWriting(app, o);
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e) == 0 ? 0 : 2;
    }
    if (g.cyberglove)
        o.cyberglove = g.cyberglove;
    if (o.cybergloves > 1 && !o.cyberglove)
        o.cyberglove = 22;
    if (g.fivedt)
        o.fivedt = g.fivedt;
    if (g.flock)
        o.flock = g.flock;
    if (o.flock_ert && o.flock.value_or(1) > 13) {
        std::fprintf(stderr, "handd-fake: --flock-ert takes at most 13 receivers: with the "
                             "ERC they are the 14 units of an FBB\n");
        return 2;
    }
    if (g.fastrak)
        o.fastrak = g.fastrak;
    for (const std::string& c : g.captures)
        o.captures[c.substr(0, c.find('='))] = c.substr(c.find('=') + 1);
    parseGloveMotion(g.glove_motion, o.motion.glove);
    parseTrackerMotion(g.tracker_motion, o.motion.tracker);
    return std::nullopt;
}

} // namespace handd::fake
