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
