// Options: config file values, flags overriding them, and error messages naming file and key.
// links: handd_app handd_config
#include <cstdio>
#include <fstream>

#include <gtest/gtest.h>

#include "config/config_error.hpp"
#include "daemon/app/options.hpp"
#include "tests/unit/app/parse_options.hpp"

using namespace handd;
using app::parseOptions;

namespace {

using handd::testing::parse;
using handd::testing::writeTemp;

} // namespace

TEST(Config, DefaultsWithoutFileOrFlags) {
    const auto out = parse({});
    ASSERT_TRUE(out.options);
    EXPECT_EQ(out.options->rate_hz, 1000.0);
    EXPECT_EQ(out.options->glove, "sim");
    EXPECT_EQ(out.options->tracker, "sim");
    EXPECT_TRUE(out.options->listen.empty());
    EXPECT_EQ(out.options->params.mode, model::Mode::Coupled);
    EXPECT_FALSE(out.options->mu_max);
}

TEST(Config, FileValuesApply) {
    const auto path = writeTemp("cfg_values.toml", R"(
listen = ["tcp://127.0.0.1:9000", "unix:/tmp/x.sock"]
rate = 500
glove = "sim:roll-sphere"
tracker = "sim:press-release"
scene = "scenes/a.toml"
mode = "grasp"
record_input = "/tmp/in.rec"
[model]
mu_max = 0.7
kt = 0.5
kr = 2
weighting = "paper"
t_durable = 0.2
t_release = 0.1
epsilon = 2e-6
rho = 0.004
tangency_tolerance = 2e-5
tau = 0.08
mu_over = "step"
torsor = "sum"
)");
    const auto out = parse({"--config", path});
    ASSERT_TRUE(out.options) << out.output;
    const auto& o = *out.options;
    EXPECT_EQ(o.listen, (std::vector<std::string>{"tcp://127.0.0.1:9000", "unix:/tmp/x.sock"}));
    EXPECT_EQ(o.rate_hz, 500.0);
    EXPECT_EQ(o.glove, "sim:roll-sphere");
    EXPECT_EQ(o.glove_origin, path + ": glove");
    EXPECT_EQ(o.tracker, "sim:press-release");
    EXPECT_EQ(o.scene, ::testing::TempDir() + "scenes/a.toml"); // relative to the file
    EXPECT_EQ(o.params.mode, model::Mode::Grasp);
    EXPECT_EQ(o.record_input, "/tmp/in.rec");
    EXPECT_EQ(o.mu_max, 0.7);
    EXPECT_EQ(o.params.kt, 0.5);
    EXPECT_EQ(o.params.kr, 2.0);
    EXPECT_EQ(o.params.weighting, model::MomentWeighting::Paper);
    EXPECT_EQ(o.params.t_durable, 0.2);
    EXPECT_EQ(o.params.t_release, 0.1);
    EXPECT_EQ(o.params.epsilon, 2e-6);
    EXPECT_EQ(o.params.rho, 0.004);
    EXPECT_EQ(o.params.tangency_tolerance, 2e-5);
    EXPECT_EQ(o.params.tau, 0.08);
    EXPECT_EQ(o.params.mu_over, model::MuOver::Step);
    EXPECT_EQ(o.params.torsor, model::Torsor::Sum);
}

TEST(Config, FlagsOverrideFile) {
    const auto path =
        writeTemp("cfg_override.toml", "rate = 500\nglove = \"sim:roll-sphere\"\nmode = \"grasp\"\n"
                                       "listen = [\"tcp://127.0.0.1:9000\"]\n");
    const auto out = parse({"--config", path, "--rate", "250", "--mode", "contact", "--listen",
                            "unix:/tmp/a.sock", "--listen", "unix:/tmp/b.sock"});
    ASSERT_TRUE(out.options) << out.output;
    EXPECT_EQ(out.options->rate_hz, 250.0);
    EXPECT_EQ(out.options->params.mode, model::Mode::Contact);
    EXPECT_EQ(out.options->listen,
              (std::vector<std::string>{"unix:/tmp/a.sock", "unix:/tmp/b.sock"}));
    // Not given as a flag: the file's value stays, with its origin.
    EXPECT_EQ(out.options->glove, "sim:roll-sphere");
    EXPECT_EQ(out.options->glove_origin, path + ": glove");
}

TEST(Config, UnknownKeyNamesFileAndKey) {
    const auto path = writeTemp("cfg_unknown.toml", "rate = 100\nspeed = 3\n");
    const auto out = parse({"--config", path});
    EXPECT_FALSE(out.options);
    EXPECT_EQ(out.exit_code, 2);
    EXPECT_NE(out.output.find(path + ": speed: expected no such key"), std::string::npos)
        << out.output;
}

TEST(Config, BadValuesNameFileAndKey) {
    struct Case {
        const char* text;
        const char* expect;
    } cases[] = {
        {"rate = -5\n", ": rate: expected a tick rate in Hz"},
        {"rate = \"fast\"\n", ": rate: expected a number"},
        {"mode = \"hover\"\n", ": mode: expected contact, grasp or coupled (got \"hover\")"},
        {"listen = [\"http://x\"]\n", ": listen[0]: expected tcp://HOST:PORT or unix:PATH"},
        {"listen = [\"unix:/a\", \"unix:/b\", \"unix:/c\", \"unix:/d\", \"unix:/e\", \"unix:/f\", "
         "\"unix:/g\", \"unix:/h\", \"unix:/i\", \"unix:/j\", \"unix:/k\", \"unix:/l\", "
         "\"unix:/m\", "
         "\"unix:/n\", \"unix:/o\", \"unix:/p\", \"unix:/q\"]\n",
         ": listen: expected at most 16 endpoints (got 17)"},
        {"[model]\nkt = -1\n", ": model.kt: expected a number in [0, 100]"},
        {"[model]\nkr = 1e300\n", ": model.kr: expected a number in [0, 100]"},
        {"[model]\nkt = nan\n", ": model.kt: expected a finite number"},
        {"[model]\nweighting = \"linear\"\n",
         ": model.weighting: expected inverse-square or paper (got \"linear\")"},
        {"[model]\nrho = 2\n", ": model.rho: expected a number in [1e-06, 1] m"},
        {"[model]\ntau = 0.5\n", ": model.tau: expected a number in [0.001, 0.1] s"},
        {"[model]\nmu_over = \"often\"\n", ": model.mu_over: expected tau or step (got \"often\")"},
        {"[model]\ntorsor = \"max\"\n", ": model.torsor: expected mean or sum (got \"max\")"},
        {"[model]\nfriction = 1\n", ": model.friction: expected no such key (known: mu_max"},
    };
    for (const auto& c : cases) {
        const auto path = writeTemp("cfg_bad.toml", c.text);
        const auto out = parse({"--config", path});
        EXPECT_FALSE(out.options) << c.text;
        EXPECT_EQ(out.exit_code, 2);
        EXPECT_NE(out.output.find(path + c.expect), std::string::npos) << out.output;
    }
}

TEST(Config, BadFlags) {
    auto out = parse({"--rate", "0"});
    EXPECT_EQ(out.exit_code, 2);
    EXPECT_NE(out.output.find("--rate: expected"), std::string::npos) << out.output;
    out = parse({"--mode", "fly"});
    EXPECT_NE(out.output.find("--mode: expected contact, grasp or coupled"), std::string::npos);
    out = parse({"--listen", "tcp://nohost"});
    EXPECT_NE(out.output.find("--listen tcp://nohost: expected"), std::string::npos) << out.output;
    out = parse({"--no-such-flag"});
    EXPECT_EQ(out.exit_code, 2);
    EXPECT_FALSE(out.options);
}

TEST(Config, MissingConfigFile) {
    const auto out = parse({"--config", "/nonexistent/handd.toml"});
    EXPECT_EQ(out.exit_code, 2);
    EXPECT_NE(out.output.find("/nonexistent/handd.toml: cannot open the config file: No such file"),
              std::string::npos)
        << out.output;
}

// Not a regular file, or larger than a config file may be: refused before anything is parsed.
TEST(Config, AConfigThatIsNoRegularFileOrTooLargeIsRefused) {
    auto out = parse({"--config", ::testing::TempDir()});
    EXPECT_EQ(out.exit_code, 2);
    EXPECT_NE(out.output.find(": not a regular file (a directory)"), std::string::npos)
        << out.output;
    out = parse({"--config", "/dev/zero"});
    EXPECT_EQ(out.exit_code, 2);
    EXPECT_NE(out.output.find("/dev/zero: not a regular file (a character device)"),
              std::string::npos)
        << out.output;
    const auto big = writeTemp("cfg_big.toml", "# " + std::string(256 * 1024, 'x') + "\n");
    out = parse({"--config", big});
    EXPECT_EQ(out.exit_code, 2);
    EXPECT_NE(out.output.find(big + ": 262147 bytes, more than the 256 KiB a config file may have"),
              std::string::npos)
        << out.output;
}

TEST(Config, VersionAndHelpExitZero) {
    auto out = parse({"--version"});
    EXPECT_FALSE(out.options);
    EXPECT_EQ(out.exit_code, 0);
    EXPECT_NE(out.output.find("1.2.3"), std::string::npos);
    out = parse({"--help"});
    EXPECT_EQ(out.exit_code, 0);
    EXPECT_NE(out.output.find("--record-input"), std::string::npos);
    EXPECT_EQ(out.output.find("--record-frames"), std::string::npos); // hidden test aid
}

TEST(Config, HandCalibrationAndServerKeys) {
    const std::string config = writeTemp("with_server.toml", R"(
hand = "my_hand.toml"
calibration = "/etc/handd/me.toml"
[server]
auth_token_file = "token"
read_token_file = "read.token"
require_read_token = true
tls_cert = "/etc/handd/cert.pem"
tls_key = "key.pem"
write_timeout_ms = 500
every_frame_queue = 100
max_clients = 8
io_uring = false
io_realtime_priority = 5
)");
    const auto out = parse({"--config", config});
    ASSERT_TRUE(out.options) << out.output;
    // Relative paths are relative to the config file, absolute ones stay.
    EXPECT_EQ(out.options->hand_file, ::testing::TempDir() + "my_hand.toml");
    EXPECT_EQ(out.options->calibration_file, "/etc/handd/me.toml");
    EXPECT_EQ(out.options->auth_token_file, ::testing::TempDir() + "token");
    EXPECT_EQ(out.options->read_token_file, ::testing::TempDir() + "read.token");
    EXPECT_TRUE(out.options->server.require_read_token);
    EXPECT_EQ(out.options->server.tls_cert_file, "/etc/handd/cert.pem");
    EXPECT_EQ(out.options->server.tls_key_file, ::testing::TempDir() + "key.pem");
    EXPECT_FALSE(parse({}).options->server.require_read_token);
    EXPECT_EQ(out.options->server.write_timeout, std::chrono::milliseconds(500));
    EXPECT_EQ(out.options->server.every_frame_queue, 100u);
    EXPECT_EQ(out.options->server.max_clients, 8u);
    EXPECT_FALSE(out.options->server.io_uring);
    EXPECT_EQ(out.options->server.io_realtime_priority, 5);
    // The defaults are the server's own, not a second copy.
    const server::ServerConfig defaults;
    EXPECT_TRUE(parse({}).options->server.io_uring);
    EXPECT_EQ(parse({}).options->server.max_clients, defaults.max_clients);
    EXPECT_EQ(parse({}).options->server.write_timeout, defaults.write_timeout);
    EXPECT_EQ(parse({}).options->server.io_realtime_priority, 10);
    // Flags override the file.
    const auto flags = parse({"--config", config, "--hand", "h.toml", "--calibration", "c.toml"});
    ASSERT_TRUE(flags.options);
    EXPECT_EQ(flags.options->hand_file, "h.toml");
    EXPECT_EQ(flags.options->calibration_file, "c.toml");
}

TEST(Config, ServerKeysAreBounded) {
    const auto out =
        parse({"--config", writeTemp("bad_queue.toml", "[server]\nevery_frame_queue = 0\n")});
    EXPECT_FALSE(out.options);
    EXPECT_EQ(out.exit_code, 2);
    EXPECT_NE(out.output.find("server.every_frame_queue"), std::string::npos) << out.output;
    EXPECT_NE(out.output.find("1..1000000"), std::string::npos) << out.output;
    const auto unknown = parse({"--config", writeTemp("bad_srv.toml", "[server]\nport = 1\n")});
    EXPECT_NE(unknown.output.find("server.port"), std::string::npos) << unknown.output;
    const auto not_bool =
        parse({"--config", writeTemp("bad_uring.toml", "[server]\nio_uring = 1\n")});
    EXPECT_EQ(not_bool.exit_code, 2);
    EXPECT_NE(not_bool.output.find("server.io_uring: expected true or false"), std::string::npos)
        << not_bool.output;
    const auto rt =
        parse({"--config", writeTemp("bad_rt.toml", "[server]\nio_realtime_priority = 100\n")});
    EXPECT_EQ(rt.exit_code, 2);
    EXPECT_NE(rt.output.find("server.io_realtime_priority"), std::string::npos) << rt.output;
    EXPECT_NE(rt.output.find("0..99"), std::string::npos) << rt.output;
}
