// The clients' shared command-line rules (clients/flags/command_line.hpp): exit 2 on a usage
// error, --version, an unknown command named, range checks and the endpoint check.
// links: handd_client_flags
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "clients/flags/command_line.hpp"

namespace flags = handd::client_flags;

namespace {

// parseCommandLine over `args` (after the program's name): nullopt or the exit status.
std::optional<int> parse(CLI::App& app, std::vector<std::string> args) {
    std::vector<const char*> argv{"prog"};
    for (const auto& a : args)
        argv.push_back(a.c_str());
    return flags::parseCommandLine(app, static_cast<int>(argv.size()), argv.data(), "prog");
}

// What a validator says of `text`: empty when it takes it.
std::string check(CLI::Validator v, std::string text) {
    return v(text);
}

} // namespace

TEST(ClientFlags, UsageErrorsExitTwoHelpAndVersionZero) {
    CLI::App app{"test"};
    flags::addVersionFlag(app, "prog");
    int n = 0;
    app.add_option("--n", n)->check(flags::integerIn(1, 5));
    EXPECT_EQ(parse(app, {"--version"}), 0);
    EXPECT_EQ(parse(app, {"--help"}), 0);
    EXPECT_EQ(parse(app, {"--bogus"}), flags::kUsageExit);
    EXPECT_EQ(parse(app, {"--n", "abc"}), flags::kUsageExit);
    EXPECT_EQ(parse(app, {"--n", "9"}), flags::kUsageExit);
    EXPECT_EQ(parse(app, {"--n", "3"}), std::nullopt);
    EXPECT_EQ(n, 3);
}

TEST(ClientFlags, AWordWhereACommandGoesIsAnUnknownCommand) {
    CLI::App app{"test"};
    app.add_subcommand("status", "");
    auto* scene = app.add_subcommand("scene", "");
    scene->add_subcommand("load", "");
    scene->require_subcommand(1);
    app.require_subcommand(1);
    ::testing::internal::CaptureStderr();
    EXPECT_EQ(parse(app, {"bogus"}), flags::kUsageExit);
    EXPECT_EQ(::testing::internal::GetCapturedStderr(),
              "prog: unknown command 'bogus' (known: status, scene)\n"
              "Run with --help for more information.\n");
    CLI::App app2{"test"};
    app2.add_subcommand("status", "");
    auto* scene2 = app2.add_subcommand("scene", "");
    scene2->add_subcommand("load", "");
    scene2->require_subcommand(1);
    app2.require_subcommand(1);
    ::testing::internal::CaptureStderr();
    EXPECT_EQ(parse(app2, {"scene", "bogus"}), flags::kUsageExit);
    EXPECT_EQ(::testing::internal::GetCapturedStderr(),
              "prog scene: unknown command 'bogus' (known: load)\n"
              "Run with --help for more information.\n");
}

TEST(ClientFlags, RangesRefuseWhatWouldQuietlyMeanNoLimit) {
    EXPECT_EQ(check(flags::positiveNumber(), "0.5"), "");
    EXPECT_EQ(check(flags::positiveNumber(), "1e-9"), "");
    for (const char* bad : {"0", "-1", "nan", "inf", "-inf", "abc", "", "1x"})
        EXPECT_EQ(check(flags::positiveNumber(), bad),
                  std::string("expected a finite number > 0, got ") + bad);
    EXPECT_EQ(check(flags::positiveNumber(1e9), "1e9"), "");
    EXPECT_EQ(check(flags::positiveNumber(1e9), "1.5e9"),
              "expected a number in (0, 1e9], got 1.5e9");
    EXPECT_EQ(check(flags::countAtLeastOne(), "1"), "");
    EXPECT_EQ(check(flags::countAtLeastOne(), "18446744073709551615"), "");
    for (const char* bad : {"0", "-1", "1.5", "abc", "18446744073709551616"})
        EXPECT_EQ(check(flags::countAtLeastOne(), bad),
                  std::string("expected a whole number >= 1, got ") + bad);
    EXPECT_EQ(check(flags::integerIn(1, 3600), "3600"), "");
    EXPECT_EQ(check(flags::integerIn(1, 3600), "abc"), "expected an integer in [1, 3600], got abc");
    EXPECT_EQ(check(flags::integerIn(1, 3600), "3601"),
              "expected an integer in [1, 3600], got 3601");
}

TEST(ClientFlags, AnEndpointThatCanNeverParseIsNamed) {
    EXPECT_EQ(flags::endpointProblem(""), ""); // the default
    EXPECT_EQ(flags::endpointProblem("unix:/run/handd/handd.sock"), "");
    EXPECT_EQ(flags::endpointProblem("tcp://127.0.0.1:7464"), "");
    EXPECT_EQ(flags::endpointProblem("tls://[::1]:7464"), "");
    EXPECT_EQ(flags::endpointProblem("bogus"),
              "endpoint 'bogus': want tcp://HOST:PORT, tls://HOST:PORT or unix:PATH");
    EXPECT_NE(flags::endpointProblem("tcp://127.0.0.1:99999").find("bad port '99999'"),
              std::string::npos);
}
