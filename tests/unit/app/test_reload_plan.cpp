// A reload's report of what needs a restart: every [server] key, each documented one, by name.
// links: handd_app handd_config
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "config/config_error.hpp"
#include "daemon/app/options.hpp"
#include "daemon/app/reload.hpp"

using namespace handd;

namespace {

std::string valueOf(const app::Options& o, const std::string& key) {
    for (const auto& [name, value] : app::serverKeyValues(o))
        if (name == key)
            return value;
    ADD_FAILURE() << "no [server] key " << key;
    return {};
}

// `key` set to a value other than its default, through the config parser.
app::Options withChanged(const std::string& key) {
    const app::Options defaults;
    const std::string was = valueOf(defaults, key);
    std::vector<std::string> candidates;
    if (was == "true" || was == "false")
        candidates = {was == "true" ? "false" : "true"};
    else if (!was.empty() && was.find_first_not_of("0123456789") == std::string::npos)
        candidates = {std::to_string(std::stoll(was) + 1), std::to_string(std::stoll(was) - 1)};
    else
        candidates = {"\"other.file\""};
    for (const auto& value : candidates) {
        app::Options fresh;
        try {
            app::applyConfigText("[server]\n" + key + " = " + value + "\n", "/etc/x/h.toml", fresh);
            return fresh;
        } catch (const config::ConfigError&) {
        }
    }
    ADD_FAILURE() << "no other value of " << key << " parses";
    return defaults;
}

std::string slurp(const std::string& path) {
    std::ifstream in(path);
    return std::string(std::istreambuf_iterator<char>(in), {});
}

// The [server] keys docs/configuration.md documents: the example's [server] block and the
// "Server limits" table's rows.
std::set<std::string> documentedServerKeys() {
    const std::string doc = slurp(std::string(HANDD_SOURCE_DIR) + "/docs/configuration.md");
    std::set<std::string> keys;
    const auto example = doc.find("\n    [server]\n");
    EXPECT_NE(example, std::string::npos);
    std::istringstream block(doc.substr(example + 1));
    std::string line;
    std::getline(block, line); // [server]
    const std::regex example_key(R"(^    ([a-z_]+) = )");
    while (std::getline(block, line) && line.rfind("    [", 0) != 0) {
        std::smatch m;
        if (std::regex_search(line, m, example_key))
            keys.insert(m[1]);
    }
    const auto table = doc.find("### Server limits (`[server]`)");
    EXPECT_NE(table, std::string::npos);
    std::istringstream rows(doc.substr(table, doc.find("\n## ", table) - table));
    const std::regex row(R"(^\| `([a-z_]+)` \|)");
    while (std::getline(rows, line)) {
        std::smatch m;
        if (std::regex_search(line, m, row))
            keys.insert(m[1]);
    }
    return keys;
}

} // namespace

// cli.md #2: 15 of them were neither applied nor reported. Each is now compared, through the
// list the parser reads them by.
TEST(ReloadPlan, ReportsAChangeToEveryServerKey) {
    const app::Options running;
    const auto keys = app::serverKeys();
    EXPECT_EQ(keys.size(), 28u);
    for (const std::string& key : keys) {
        const app::Options fresh = withChanged(key);
        const app::ReloadPlan plan = app::planReload(running, fresh);
        ASSERT_EQ(plan.restart_only.size(), 1u) << key;
        EXPECT_EQ(plan.restart_only[0],
                  "server." + key + " " + valueOf(running, key) + " -> " + valueOf(fresh, key))
            << key;
        EXPECT_TRUE(plan.controls.empty()) << key;
        // And it is not applied: what runs keeps the value it started with.
        EXPECT_EQ(valueOf(app::afterReload(running, fresh), key), valueOf(running, key)) << key;
    }
}

TEST(ReloadPlan, NamesTheServerKeysTheAuditFoundUnreported) {
    app::Options fresh;
    app::applyConfigText("[server]\nhandshake_timeout_ms = 100\nmax_message_bytes = 2048\n"
                         "max_tcp_clients = 5\nmax_clients_per_peer = 2\n",
                         "h.toml", fresh);
    const app::ReloadPlan plan = app::planReload(app::Options{}, fresh);
    EXPECT_EQ(plan.restart_only,
              (std::vector<std::string>{"server.max_tcp_clients 192 -> 5",
                                        "server.max_clients_per_peer 32 -> 2",
                                        "server.max_message_bytes 65536 -> 2048",
                                        "server.handshake_timeout_ms 2000 -> 100"}));
}

// Every key docs/configuration.md documents for [server] is one the parser knows (and so one
// a reload reports), and every key the parser knows is documented.
TEST(ReloadPlan, TheDocumentedServerKeysAreTheParsersKeys) {
    const std::set<std::string> documented = documentedServerKeys();
    const auto known = app::serverKeys();
    EXPECT_EQ(documented, std::set<std::string>(known.begin(), known.end()));
}

// cli.md #13: the log target by its name, as the config file spells it.
TEST(ReloadPlan, NamesTheLogTarget) {
    app::Options fresh;
    app::applyConfigText("log_target = \"stderr\"\n", "h.toml", fresh);
    EXPECT_EQ(app::planReload(app::Options{}, fresh).restart_only,
              std::vector<std::string>{"log_target auto -> stderr"});
    app::Options journal;
    app::applyConfigText("log_target = \"journal\"\n", "h.toml", journal);
    EXPECT_EQ(app::planReload(fresh, journal).restart_only,
              std::vector<std::string>{"log_target stderr -> journal"});
}

namespace {

// A config file's options as handd reads them, at start or on a reload.
app::Options fromConfig(const std::string& text) {
    app::Options o;
    app::applyConfigText(text, "/etc/x/h.toml", o);
    return o;
}

std::string single(const std::string& glove, const std::string& tracker) {
    return "glove = \"" + glove + "\"\n[tracker]\nspec = \"" + tracker + "\"\n";
}

// The reload's refusal of `fresh` over `running`; empty when it plans.
std::string reloadError(const app::Options& running, const app::Options& fresh) {
    try {
        app::planReload(running, fresh);
    } catch (const config::ConfigError& e) {
        return e.what();
    }
    return "";
}

constexpr const char* kGlove = "cyberglove:/dev/handd-none-g";
constexpr const char* kTracker = "flock:/dev/handd-none-t?reset=none";

} // namespace

// devices.md #2: a changed device spec is parsed on a reload as at start; one that a start
// refuses (an unknown key, an unknown kind, a value out of range) fails the reload with the
// start's message, naming the file, the key, the spec and the spec's key.
TEST(ReloadPlan, AChangedDeviceSpecThatAStartRefusesFailsTheReload) {
    const app::Options running = fromConfig(single(kGlove, kTracker));
    EXPECT_EQ(
        reloadError(running, fromConfig(single(std::string(kGlove) + "?chanels=22", kTracker))),
        "/etc/x/h.toml: glove: spec \"cyberglove:/dev/handd-none-g?chanels=22\": unknown "
        "key \"chanels\" (keys: baud, channels, mode, rate, timestamp, status)");
    EXPECT_EQ(reloadError(running, fromConfig(single("dataglove:/dev/handd-none-g", kTracker))),
              "/etc/x/h.toml: glove: expected a glove spec (sim, cyberglove, 5dt, 5dt-usb, "
              "replay; handd --help lists the forms), got \"dataglove:/dev/handd-none-g\"");
    const std::string birds =
        reloadError(running, fromConfig(single(kGlove, std::string(kTracker) + "&birds=0")));
    EXPECT_EQ(birds.rfind("/etc/x/h.toml: tracker.spec: spec "
                          "\"flock:/dev/handd-none-t?reset=none&birds=0\": key \"birds\": ",
                          0),
              0u)
        << birds;
    // The [[hand]] tables' specs too.
    const std::string tables =
        "[[hand]]\nglove = \"" + std::string(kGlove) + "\"\ntracker = \"" + kTracker + "\"\n";
    const app::Options hands = fromConfig(tables);
    std::string bad = tables;
    bad.replace(bad.find("reset=none"), 10, "reset=never");
    const std::string table_error = reloadError(hands, fromConfig(bad));
    EXPECT_EQ(table_error.rfind("/etc/x/h.toml: hand[0].tracker: spec "
                                "\"flock:/dev/handd-none-t?reset=never\": key \"reset\": ",
                                0),
              0u)
        << table_error;
}

// A valid changed spec still only needs a restart: reported, not applied, and nothing else is
// said of it (changing `[tracker] spec` changes no placement key).
TEST(ReloadPlan, AValidChangedDeviceSpecNeedsARestartAndIsNoPlacementChange) {
    const app::Options running = fromConfig(single(kGlove, kTracker));
    const app::ReloadPlan glove =
        app::planReload(running, fromConfig(single(std::string(kGlove) + "?rate=50", kTracker)));
    EXPECT_EQ(glove.restart_only, std::vector<std::string>{"glove cyberglove:/dev/handd-none-g -> "
                                                           "cyberglove:/dev/handd-none-g?rate=50"});
    const app::ReloadPlan tracker = app::planReload(
        running, fromConfig(single(kGlove, std::string(kTracker) + "&hemisphere=aft")));
    EXPECT_EQ(tracker.restart_only,
              std::vector<std::string>{"tracker flock:/dev/handd-none-t?reset=none -> "
                                       "flock:/dev/handd-none-t?reset=none&hemisphere=aft"});
    // The spec moved from the top-level key into [tracker]: no placement key either.
    const app::Options top =
        fromConfig("glove = \"" + std::string(kGlove) + "\"\ntracker = \"" + kTracker + "\"\n");
    EXPECT_TRUE(app::planReload(top, running).restart_only.empty())
        << app::planReload(top, running).restart_only[0];
    // A placement key is reported by its name.
    const app::ReloadPlan placed = app::planReload(
        running, fromConfig(single(kGlove, kTracker) + "hemisphere = \"lower\"\nunits = \"cm\"\n"));
    EXPECT_EQ(placed.restart_only,
              std::vector<std::string>{"[tracker] placement changed (hemisphere, units)"});
}

// devices.md #6: a reload to a glove and a tracker on one serial port fails, as the start.
TEST(ReloadPlan, AGloveAndATrackerOnOnePortFailTheReload) {
    const app::Options running = fromConfig(single(kGlove, kTracker));
    EXPECT_EQ(reloadError(running, fromConfig(single(kGlove, "flock:/dev/handd-none-g"))),
              "/etc/x/h.toml: tracker.spec and /etc/x/h.toml: glove: \"flock:/dev/handd-none-g\" "
              "and \"cyberglove:/dev/handd-none-g\" name one serial port (/dev/handd-none-g): a "
              "glove and a tracker each need a port of their own");
}
