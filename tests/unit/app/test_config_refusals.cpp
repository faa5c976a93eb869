// Config values once taken quietly, now refused naming the flag or key: an empty listen,
// an endpoint given twice, empty file names, the mode given at top level and in [model].
// links: handd_app handd_config
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "daemon/app/options.hpp"
#include "tests/unit/app/parse_options.hpp"

using namespace handd;

namespace {

using handd::testing::parse;
using handd::testing::writeTemp;

// The config `text` parsed; the outcome's message (empty when it was accepted).
std::string refusalOf(const std::string& name, const std::string& text) {
    const std::string path = writeTemp(name, text);
    const auto out = parse({"--config", path});
    if (out.options)
        return {};
    EXPECT_EQ(out.exit_code, 2) << out.output;
    return out.output;
}

} // namespace

// cli.md #4: `listen = []` meant the defaults, TCP 7464 among them.
TEST(ConfigRefusals, AnEmptyListenIsRefused) {
    const std::string path = writeTemp("cfg_listen_empty.toml", "listen = []\n");
    const auto out = parse({"--config", path});
    EXPECT_FALSE(out.options);
    EXPECT_EQ(out.exit_code, 2);
    EXPECT_EQ(out.output, "handd: " + path +
                              ": listen: expected at least one endpoint (leave the key out for "
                              "the defaults)\n");
}

// cli.md #4: the second of two equal endpoints failed to bind as "another server is
// answering there", the other server being the daemon itself.
TEST(ConfigRefusals, AnEndpointGivenTwiceIsRefusedAsADuplicate) {
    const std::string path = writeTemp("cfg_listen_twice.toml",
                                       "listen = [\"unix:/tmp/fixcfg/a.sock\", "
                                       "\"tcp://127.0.0.1:17701\", \"unix:/tmp/fixcfg/a.sock\"]\n");
    auto out = parse({"--config", path});
    EXPECT_FALSE(out.options);
    EXPECT_EQ(out.exit_code, 2);
    EXPECT_EQ(out.output, "handd: " + path +
                              ": listen[2]: expected each endpoint once (unix:/tmp/fixcfg/a.sock "
                              "binds where unix:/tmp/fixcfg/a.sock does: a duplicate)\n");
    // The same place spelt otherwise, and TLS on a TCP endpoint's port, bind there too.
    EXPECT_NE(refusalOf("cfg_listen_twice2.toml",
                        "listen = [\"unix:/tmp/fixcfg/a.sock\", \"unix:///tmp/fixcfg/./a.sock\"]\n")
                  .find(": listen[1]: expected each endpoint once"),
              std::string::npos);
    EXPECT_NE(refusalOf("cfg_listen_twice3.toml",
                        "listen = [\"tcp://127.0.0.1:17702\", \"tls://127.0.0.1:17702\"]\n")
                  .find(": listen[1]: expected each endpoint once"),
              std::string::npos);
    // Different places are fine.
    EXPECT_EQ(refusalOf("cfg_listen_two.toml",
                        "listen = [\"tcp://127.0.0.1:17702\", \"tcp://127.0.0.1:17703\", "
                        "\"unix:/tmp/fixcfg/a.sock\", \"unix:/tmp/fixcfg/b.sock\"]\n"),
              "");

    out = parse({"--listen", "tcp://127.0.0.1:17704", "--listen", "tcp://127.0.0.1:17704"});
    EXPECT_FALSE(out.options);
    EXPECT_EQ(out.exit_code, 2);
    EXPECT_EQ(out.output, "handd: --listen tcp://127.0.0.1:17704: expected each endpoint once "
                          "(tcp://127.0.0.1:17704 binds where tcp://127.0.0.1:17704 does: a "
                          "duplicate)\n");
}

// cli.md #7: an empty value read as "not given", and the daemon ran on its defaults.
TEST(ConfigRefusals, EmptyFileFlagsAreRefusedNamingTheFlag) {
    for (const char* flag : {"--config", "--scene", "--hand", "--calibration", "--auth-token-file",
                             "--record-input"}) {
        const auto out = parse({flag, ""});
        EXPECT_FALSE(out.options) << flag;
        EXPECT_EQ(out.exit_code, 2) << flag;
        EXPECT_EQ(out.output,
                  "handd: " + std::string(flag) + ": expected a file name (got an empty value)\n");
    }
}

TEST(ConfigRefusals, EmptyFileKeysAreRefusedNamingTheKey) {
    for (const std::string key :
         {"scene", "hand", "calibration", "record_input", "server.auth_token_file",
          "server.read_token_file", "server.tls_cert", "server.tls_key", "server.tls_client_ca",
          "hand[0].hand", "hand[0].calibration"}) {
        std::string text;
        if (key.rfind("server.", 0) == 0)
            text = "[server]\n" + key.substr(7) + " = \"\"\n";
        else if (key.rfind("hand[0].", 0) == 0)
            text = "[[hand]]\nglove = \"sim\"\ntracker = \"sim\"\n" + key.substr(8) + " = \"\"\n";
        else
            text = key + " = \"\"\n";
        const std::string path = writeTemp("cfg_empty_path.toml", text);
        const auto out = parse({"--config", path});
        EXPECT_FALSE(out.options) << key;
        EXPECT_EQ(out.output,
                  "handd: " + path + ": " + key + ": expected a file name (got an empty string)\n")
            << key;
    }
}

// cli.md #15: `mode` and `[model] mode` both given were accepted, [model] winning.
TEST(ConfigRefusals, TheModeGivenTwiceIsRefused) {
    const std::string path =
        writeTemp("cfg_mode_twice.toml", "mode = \"grasp\"\n[model]\nmode = \"contact\"\n");
    const auto out = parse({"--config", path});
    EXPECT_FALSE(out.options);
    EXPECT_EQ(out.exit_code, 2);
    EXPECT_EQ(out.output, "handd: " + path +
                              ": model.mode: expected the mode given once (the top-level mode "
                              "gives another: keep one of them)\n");
    // Either alone still works, as it always did, and so do both when they agree.
    for (const char* text : {"mode = \"grasp\"\n", "[model]\nmode = \"grasp\"\n",
                             "mode = \"grasp\"\n[model]\nmode = \"grasp\"\n"}) {
        const auto one = parse({"--config", writeTemp("cfg_mode_once.toml", text)});
        ASSERT_TRUE(one.options) << one.output;
        EXPECT_EQ(one.options->params.mode, model::Mode::Grasp) << text;
    }
}

// cli.md #15: the lowering of io_realtime_priority warns only about a value the operator set.
TEST(ConfigRefusals, TheIoPriorityRecordsWhetherTheConfigSetIt) {
    auto out = parse({});
    ASSERT_TRUE(out.options);
    EXPECT_EQ(out.options->io_realtime_priority_origin, "");
    const std::string path = writeTemp("cfg_io_prio.toml", "[server]\nio_realtime_priority = 5\n");
    out = parse({"--config", path});
    ASSERT_TRUE(out.options) << out.output;
    EXPECT_EQ(out.options->server.io_realtime_priority, 5);
    EXPECT_EQ(out.options->io_realtime_priority_origin, path + ": server.io_realtime_priority");
}
