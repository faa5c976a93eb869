// systemd/handd.toml against the parser: every [server] and [tracker] key shown, the commented
// out ones at their defaults, and each range its comments state the one the parser enforces.
// links: handd_app handd_config
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "config/config_error.hpp"
#include "daemon/app/options.hpp"
#include "daemon/app/token_file.hpp"
#include "os/secret_file.hpp"

using namespace handd;

namespace {

const std::string kConfig = std::string(HANDD_SOURCE_DIR) + "/systemd/handd.toml";

std::vector<std::string> lines() {
    std::ifstream in(kConfig);
    std::vector<std::string> out;
    for (std::string line; std::getline(in, line);)
        out.push_back(line);
    EXPECT_FALSE(out.empty()) << kConfig;
    return out;
}

const std::regex kKeyLine(R"(^(# )?([a-z_]+) = (.*)$)");

// A key line of the example: its table ("" top level, "server", "model", "tracker", "hand"),
// whether it is commented out, and the comment lines just above it.
struct KeyLine {
    std::string table, key, value, comment;
    bool commented_out = false;
};

std::vector<KeyLine> keyLines() {
    std::vector<KeyLine> out;
    std::string table, comment;
    for (const std::string& line : lines()) {
        std::smatch m;
        if (line == "[server]" || line == "[model]")
            table = line.substr(1, line.size() - 2);
        else if (line == "# [tracker]")
            table = "tracker";
        else if (line == "# [[hand]]")
            table = "hand";
        if (std::regex_match(line, m, kKeyLine)) {
            out.push_back({table, m[2], m[3], comment, m[1].matched});
            comment.clear();
        } else if (line.rfind("# ", 0) == 0) {
            comment += line.substr(2) + " ";
        } else {
            comment.clear();
        }
    }
    return out;
}

bool parses(const std::string& table, const std::string& key, const std::string& value) {
    app::Options o;
    try {
        app::applyConfigText((table.empty() ? "" : "[" + table + "]\n") + key + " = " + value +
                                 "\n",
                             "handd.toml", o);
        return true;
    } catch (const config::ConfigError&) {
        return false;
    }
}

bool integral(const std::string& text) {
    return text.find_first_of(".e") == std::string::npos;
}

} // namespace

// docs/configuration.md calls it the example with every key: every [server] key and every
// [tracker] placement key is in it, set or commented out.
TEST(ExampleConfigKeys, ShowsEveryServerAndTrackerKey) {
    std::set<std::string> server, tracker;
    for (const KeyLine& k : keyLines()) {
        if (k.table == "server")
            server.insert(k.key);
        if (k.table == "tracker")
            tracker.insert(k.key);
    }
    const auto known = app::serverKeys();
    EXPECT_EQ(server, std::set<std::string>(known.begin(), known.end()));
    for (const char* key : {"spec", "world_from_transmitter", "tracker_from_wrist", "hemisphere",
                            "units", "filter", "min_cutoff", "beta", "d_cutoff"})
        EXPECT_TRUE(tracker.count(key)) << key;
}

// The commented-out [server] keys are shown at their defaults (the paths, which have none,
// are examples): uncommented, they change nothing.
TEST(ExampleConfigKeys, TheCommentedOutServerKeysAreTheDefaults) {
    std::string text = "[server]\n";
    for (const KeyLine& k : keyLines())
        if (k.table == "server" && k.value.front() != '"')
            text += k.key + " = " + k.value + "\n";
    app::Options shown;
    app::applyConfigText(text, "handd.toml", shown);
    EXPECT_EQ(app::serverKeyValues(shown), app::serverKeyValues(app::Options{}));
}

// A range "(LO..HI" in a key's comment is the parser's: both ends accepted, beyond refused;
// every number shown has one.
TEST(ExampleConfigKeys, EveryRangeItStatesIsTheParsers) {
    const std::regex range(R"(\(([-+]?[0-9][0-9.e+-]*?)\.\.([-+]?[0-9][0-9e+-]*(\.[0-9]+)?))");
    int checked = 0;
    for (const KeyLine& k : keyLines()) {
        if (k.table != "" && k.table != "server" && k.table != "model")
            continue;
        std::smatch m;
        if (!std::regex_search(k.comment, m, range)) {
            // A number's comment says which numbers (the rate's once said "<= 20000").
            EXPECT_FALSE(std::regex_match(k.value, std::regex(R"(-?[0-9][0-9.e+-]*)")))
                << k.key << ": no (LO..HI) range in its comment: " << k.comment;
            continue;
        }
        const std::string lo = m[1], hi = m[2];
        EXPECT_TRUE(parses(k.table, k.key, lo)) << k.key << " = " << lo;
        EXPECT_TRUE(parses(k.table, k.key, hi)) << k.key << " = " << hi;
        std::string below, above;
        if (integral(lo) && integral(hi)) {
            below = std::to_string(std::stoll(lo) - 1);
            above = std::to_string(std::stoll(hi) + 1);
        } else {
            const double l = std::stod(lo), h = std::stod(hi);
            std::ostringstream b, a;
            b.precision(17);
            a.precision(17);
            b << l - (h - l) / 100;
            a << h + (h - l) / 100;
            below = b.str();
            above = a.str();
        }
        EXPECT_FALSE(parses(k.table, k.key, below)) << k.key << " = " << below;
        EXPECT_FALSE(parses(k.table, k.key, above)) << k.key << " = " << above;
        ++checked;
    }
    EXPECT_GE(checked, 30); // the rate, the priorities, the [server] limits, the [model] table
}

// The token rule its comment states (it once said 16 characters) is the token reader's.
TEST(ExampleConfigKeys, TheTokenCommentStatesTheRealRule) {
    for (const KeyLine& k : keyLines())
        if (k.key == "auth_token_file") {
            EXPECT_NE(k.comment.find("at least 128 bits: 32 or more hex digits"), std::string::npos)
                << k.comment;
            EXPECT_NE(k.comment.find("22 or more base64 characters"), std::string::npos)
                << k.comment;
            EXPECT_EQ(os::tokenStrengthProblem(std::string(32, 'a')), "");
            EXPECT_NE(os::tokenStrengthProblem(std::string(31, 'a')), "");
            EXPECT_EQ(os::tokenStrengthProblem(std::string(22, 'z')), "");
            EXPECT_NE(os::tokenStrengthProblem(std::string(21, 'z')), "");
            EXPECT_NE(os::tokenStrengthProblem("abcdefghijklmnop"), ""); // 16 characters
            return;
        }
    ADD_FAILURE() << "no auth_token_file";
}
