// The real handd binary: bad flags, config keys and scene values exit 2 naming file and key.
#include <cstdio>
#include <fstream>
#include <string>

#include <sys/stat.h>
#include <sys/wait.h>

#include <gtest/gtest.h>

namespace {

struct Outcome {
    int exit_code = -1;
    std::string output; // stdout and stderr
};

Outcome runHandd(const std::string& args) {
    const std::string command = std::string(HANDD_BIN) + " " + args + " 2>&1";
    Outcome run;
    FILE* pipe = popen(command.c_str(), "r");
    char buffer[4096];
    std::size_t n;
    while ((n = fread(buffer, 1, sizeof buffer, pipe)) > 0)
        run.output.append(buffer, n);
    const int status = pclose(pipe);
    run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return run;
}

std::string writeTemp(const std::string& name, const std::string& text) {
    const std::string path = ::testing::TempDir() + name;
    std::ofstream(path) << text;
    return path;
}

// Listen on a private Unix socket only, so tests never fight over the default TCP port.
std::string privateListen(const std::string& name) {
    return "--listen unix:" + ::testing::TempDir() + name + ".sock";
}

} // namespace

TEST(DaemonCli, Version) {
    const Outcome run = runHandd("--version");
    EXPECT_EQ(run.exit_code, 0);
    EXPECT_EQ(run.output.rfind("handd ", 0), 0u) << run.output;
}

TEST(DaemonCli, UnknownFlagExits2) {
    const Outcome run = runHandd("--frobnicate");
    EXPECT_EQ(run.exit_code, 2);
    EXPECT_NE(run.output.find("--frobnicate"), std::string::npos) << run.output;
}

TEST(DaemonCli, BadFlagValueNamesTheFlag) {
    const Outcome run = runHandd("--rate -3");
    EXPECT_EQ(run.exit_code, 2);
    EXPECT_NE(run.output.find("--rate"), std::string::npos) << run.output;
}

TEST(DaemonCli, BadConfigKeyNamesFileAndKey) {
    const auto config = writeTemp("cli_bad.toml", "rate = 100\nglvoe = \"sim\"\n");
    const Outcome run = runHandd("--config " + config);
    EXPECT_EQ(run.exit_code, 2);
    EXPECT_NE(run.output.find(config + ": glvoe: expected no such key"), std::string::npos)
        << run.output;
}

TEST(DaemonCli, BadSceneValueNamesFileAndKey) {
    const auto scene = writeTemp("cli_scene.toml", "[[object]]\nid = 1\nshape = \"sphere\"\n"
                                                   "radius = -0.1\nposition = [0, 0, 0]\n");
    const Outcome run = runHandd("--scene " + scene + " " + privateListen("cli_scene"));
    EXPECT_EQ(run.exit_code, 2);
    EXPECT_NE(run.output.find(scene + ": object[0].radius: expected a positive number"),
              std::string::npos)
        << run.output;
}

TEST(DaemonCli, SceneFromConfigNamesTheScene) {
    const auto scene = writeTemp("cli_scene2.toml", "[[object]]\nid = 1\nshape = \"cone\"\n");
    const auto config = writeTemp("cli_scene2_cfg.toml", "scene = \"" + scene + "\"\n");
    const Outcome run = runHandd("--config " + config + " " + privateListen("cli_scene2"));
    EXPECT_EQ(run.exit_code, 2);
    EXPECT_NE(run.output.find(scene + ": object[0].shape"), std::string::npos) << run.output;
}

TEST(DaemonCli, UnknownDeviceSpecNamesItsOrigin) {
    Outcome run = runHandd("--glove cyberglove9000 " + privateListen("cli_dev"));
    EXPECT_EQ(run.exit_code, 2);
    EXPECT_NE(run.output.find("--glove: expected a glove spec"), std::string::npos) << run.output;
    run = runHandd("--tracker sim:no-such-scenario " + privateListen("cli_dev"));
    EXPECT_EQ(run.exit_code, 2);
    EXPECT_NE(run.output.find("--tracker: expected a scenario name"), std::string::npos)
        << run.output;
    run = runHandd("--glove replay:/nonexistent.rec --tracker sim " + privateListen("cli_dev"));
    EXPECT_EQ(run.exit_code, 2);
}

TEST(DaemonCli, BadHandFileNamesFileAndKey) {
    const std::string hand =
        writeTemp("bad_hand.toml", "[finger.index]\nsegments = [0.04, 0, 0.02]\n");
    const Outcome run =
        runHandd("--hand " + hand + " " + privateListen("cli_hand") + " --duration 5");
    EXPECT_EQ(run.exit_code, 2);
    EXPECT_NE(run.output.find(hand + ": finger.index.segments"), std::string::npos) << run.output;
}

// The hand's side: a hand file that says left with a right glove is refused, naming the file
// and both sides; so are a glove and a tracker played by different hands.
TEST(DaemonCli, HandFileAndGloveOnDifferentSidesAreRefused) {
    const std::string hand = writeTemp("left_hand.toml", "side = \"left\"\n");
    Outcome run =
        runHandd("--hand " + hand + " --glove sim:roll-sphere --tracker sim:roll-sphere " +
                 privateListen("cli_side") + " --duration 5");
    EXPECT_EQ(run.exit_code, 2);
    EXPECT_NE(run.output.find(hand + ": side: the file says left but --glove sim:roll-sphere is "
                                     "a right glove"),
              std::string::npos)
        << run.output;
    run = runHandd("--glove 'sim:roll-sphere?side=left' --tracker sim:roll-sphere " +
                   privateListen("cli_side") + " --duration 5");
    EXPECT_EQ(run.exit_code, 2);
    EXPECT_NE(run.output.find("--tracker: sim:roll-sphere: side differs"), std::string::npos)
        << run.output;
    // The same side everywhere runs.
    run = runHandd("--hand " + hand +
                   " --glove 'sim:still-hand?side=left' --tracker 'sim:still-hand?side=left' " +
                   privateListen("cli_side") + " --duration 0.2");
    EXPECT_EQ(run.exit_code, 0) << run.output;
}

TEST(DaemonCli, CalibrationForAnotherGloveIsRefused) {
    const std::string cal = writeTemp("other_glove.toml", "layout = \"5dt5\"\n");
    const Outcome run =
        runHandd("--calibration " + cal + " " + privateListen("cli_cal") + " --duration 5");
    EXPECT_EQ(run.exit_code, 2);
    // The file and its key, as every configuration error names them (cli.md #15).
    EXPECT_NE(run.output.find("handd: " + cal +
                              ": layout: expected cyberglove22, the layout of sim:demo (the file "
                              "says 5dt5)"),
              std::string::npos)
        << run.output;
}

TEST(DaemonCli, ShortAuthTokenIsRefused) {
    const std::string token = writeTemp("short_token", "abc\n");
    chmod(token.c_str(), 0600);
    const Outcome run =
        runHandd("--auth-token-file " + token + " " + privateListen("cli_tok") + " --duration 5");
    EXPECT_EQ(run.exit_code, 2);
    EXPECT_NE(run.output.find("128 bits"), std::string::npos) << run.output;
}

TEST(DaemonCli, BadServerKeyNamesFileAndKey) {
    const std::string config = writeTemp("bad_server.toml", "[server]\nwrite_timeout_ms = 1\n");
    const Outcome run =
        runHandd("--config " + config + " " + privateListen("cli_srv") + " --duration 5");
    EXPECT_EQ(run.exit_code, 2);
    EXPECT_NE(run.output.find(config + ": server.write_timeout_ms"), std::string::npos)
        << run.output;
}

TEST(DaemonCli, RunsForItsDurationAndExitsZero) {
    const Outcome run = runHandd("--duration 0.5 --rate 500 " + privateListen("cli_run"));
    EXPECT_EQ(run.exit_code, 0) << run.output;
}

// cli.md #4: two equal endpoints are one endpoint given twice, not "another server".
TEST(DaemonCli, AnEndpointGivenTwiceIsRefused) {
    const std::string listen = privateListen("cli_twice");
    const Outcome run = runHandd(listen + " " + listen + " --duration 5");
    EXPECT_EQ(run.exit_code, 2);
    EXPECT_NE(run.output.find(": expected each endpoint once"), std::string::npos) << run.output;
    EXPECT_EQ(run.output.find("another server"), std::string::npos) << run.output;
}

// cli.md #7: `--config "$CFG"` with CFG empty ran on the defaults without a word.
TEST(DaemonCli, AnEmptyFileFlagIsRefused) {
    for (const char* flag : {"--config", "--scene", "--hand", "--calibration", "--auth-token-file",
                             "--record-input"}) {
        const Outcome run =
            runHandd(std::string(flag) + " '' " + privateListen("cli_empty") + " --duration 0.5");
        EXPECT_EQ(run.exit_code, 2) << flag << ": " << run.output;
        EXPECT_NE(run.output.find(std::string("handd: ") + flag +
                                  ": expected a file name (got an empty value)"),
                  std::string::npos)
            << run.output;
    }
}

// cli.md #15: the default io priority lowered under a loop at 0 is the documented behaviour,
// not a warning; a priority the config set and the daemon lowers is one, naming the file.
TEST(DaemonCli, TheIoPriorityWarningIsForAValueTheOperatorSet) {
    Outcome run = runHandd("--realtime-priority 0 " + privateListen("cli_io") + " --duration 0.5");
    EXPECT_EQ(run.exit_code, 0) << run.output;
    // (Other warnings, a loop late on a loaded machine, are not this test's.)
    EXPECT_EQ(run.output.find("[warn] server.io_realtime_priority"), std::string::npos)
        << run.output;
    EXPECT_EQ(run.output.find("lowered to"), std::string::npos) << run.output;
    EXPECT_NE(run.output.find("[info] io threads at priority 0 instead of the default 10"),
              std::string::npos)
        << run.output;
    const std::string config =
        writeTemp("io_priority.toml", "[server]\nio_realtime_priority = 5\n");
    run = runHandd("--config " + config + " --realtime-priority 0 " + privateListen("cli_io") +
                   " --duration 0.5");
    EXPECT_EQ(run.exit_code, 0) << run.output;
    EXPECT_NE(run.output.find("[warn] " + config +
                              ": server.io_realtime_priority 5 lowered to 0: the io threads run "
                              "below the loop (realtime_priority 0)"),
              std::string::npos)
        << run.output;
}

// cli.md #15: `mode` and `[model] mode` in one file: which one counted was [model]'s.
TEST(DaemonCli, TheModeGivenTwiceIsRefused) {
    const std::string config =
        writeTemp("mode_twice.toml", "mode = \"grasp\"\n[model]\nmode = \"contact\"\n");
    const Outcome run =
        runHandd("--config " + config + " " + privateListen("cli_mode") + " --duration 0.5");
    EXPECT_EQ(run.exit_code, 2) << run.output;
    EXPECT_NE(run.output.find(config + ": model.mode: expected the mode given once"),
              std::string::npos)
        << run.output;
}
