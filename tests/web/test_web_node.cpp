// Foxglove's npm client (@foxglove/ws-protocol) with protobufjs, decoding from the advertised
// schema alone, against the client library's frames of the same ticks.
#include <filesystem>
#include <map>
#include <mutex>
#include <regex>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "handd/client.hpp"
#include "handd/subscriptions.hpp"
#include "tests/web/library_frames.hpp"
#include "tests/web/web_fixture.hpp"

namespace handd::testing {
namespace {

using nlohmann::json;

} // namespace

// npm ci into the build tree once (offline from ~/.npm when it has the packages), under a lock:
// the tests that use it may start at once. The scripts run from the source tree with
// NODE_PATH (nodeCommand), so nothing is copied.
bool nodeModules(std::string& why) {
    namespace fs = std::filesystem;
    const fs::path dir = HANDD_WEB_NODE_DIR;
    fs::create_directories(dir);
    for (const char* f : {"package.json", "package-lock.json"})
        if (!fs::exists(dir / f))
            fs::copy_file(fs::path(HANDD_WEB_NODE_SOURCE) / f, dir / f,
                          fs::copy_options::overwrite_existing);
    int status = 0;
    why = runCommand("cd '" + dir.string() +
                         "' && flock .npm-lock sh -c '[ -d node_modules/protobufjs ] && [ -d "
                         "node_modules/@foxglove/ws-protocol ] || npm ci --prefer-offline "
                         "--no-audit --no-fund' 2>&1",
                     status);
    return status == 0;
}

std::string nodeCommand(const std::string& script) {
    return "NODE_PATH='" HANDD_WEB_NODE_DIR "/node_modules' node '" HANDD_WEB_NODE_SOURCE "/" +
           script + "'";
}

namespace {

TEST_F(WebStream, FoxglovesNodeClientDecodesTheLibrarysFrames) {
    std::string why;
    ASSERT_TRUE(nodeModules(why)) << why;
    client::Options options;
    // Only what is compared (top-level fields come in every subscription's frames): a smaller
    // stream keeps up better on a loaded host.
    options.subscription =
        client::everyFrameSubscription({v1::CONTENT_SENSORS, v1::CONTENT_OBJECTS});
    LibraryFrames<v1::Frame> reference(daemon_->tcp(), options,
                                       [](const v1::Frame& f) { return f; });
    auto& library = reference.frames;
    int status = 0;
    const std::string out = runCommand(nodeCommand("foxglove_frames.js") + " ws://127.0.0.1:" +
                                           std::to_string(gateway_->port()) + "/ 30 2>&1",
                                       status);
    // The library's EVERY_FRAME stream may lag behind the gateway's newest frames on a loaded
    // host: wait until it has caught up with the last seq node printed.
    std::uint64_t last_seq = 0;
    const std::regex seq_re("\"seq\":\"(\\d+)\"");
    for (auto it = std::sregex_iterator(out.begin(), out.end(), seq_re);
         it != std::sregex_iterator(); ++it)
        last_seq = std::max<std::uint64_t>(last_seq, std::stoull((*it)[1]));
    reference.waitFor(last_seq);
    reference.stop();
    ASSERT_EQ(status, 0) << out;
    std::istringstream lines(out);
    std::string line;
    std::getline(lines, line);
    const json channels = json::parse(line)["channels"];
    ASSERT_EQ(channels.size(), 5u);
    EXPECT_EQ(channels[0]["topic"], "/handd/frame");
    EXPECT_EQ(channels[0]["schemaName"], "handd.v1.Frame");
    EXPECT_EQ(channels[1]["schemaName"], "foxglove.SceneUpdate");
    int compared = 0;
    std::lock_guard lock(reference.mutex);
    while (std::getline(lines, line)) {
        const json f = json::parse(line);
        const std::uint64_t seq = std::stoull(f["seq"].get<std::string>());
        const auto it = library.find(seq);
        if (it == library.end())
            continue;
        const v1::Frame& want = it->second;
        EXPECT_EQ(f["tick"].get<std::string>(), std::to_string(want.tick()));
        EXPECT_DOUBLE_EQ(f["timeS"].get<double>(), want.time_s());
        EXPECT_EQ(f["timestamp"].get<std::string>(), std::to_string(want.tick_wall_ns()));
        ASSERT_EQ(f["sensors"].size(), static_cast<std::size_t>(want.sensors_size()));
        for (int i = 0; i < want.sensors_size(); ++i) {
            const auto& s = want.sensors(i);
            const json& g = f["sensors"][i];
            EXPECT_EQ(g["index"].get<int>(), s.index());
            EXPECT_EQ(g["state"].get<int>(), static_cast<int>(s.state()));
            if (std::isfinite(s.mu())) {
                EXPECT_DOUBLE_EQ(g["mu"].get<double>(), s.mu());
            }
            EXPECT_DOUBLE_EQ(g["displayed"]["x"].get<double>(), s.displayed_centre().x());
            EXPECT_DOUBLE_EQ(g["displayed"]["z"].get<double>(), s.displayed_centre().z());
        }
        ASSERT_EQ(f["objects"].size(), static_cast<std::size_t>(want.objects_size()));
        for (int i = 0; i < want.objects_size(); ++i)
            EXPECT_DOUBLE_EQ(f["objects"][i]["position"]["y"].get<double>(),
                             want.objects(i).world_from_object().position().y());
        ++compared;
    }
    // Not every one: a reference that fell behind on a loaded host and connected again has gaps.
    EXPECT_GE(compared, 5) << "library frames " << library.size() << " ("
                           << (library.empty() ? 0 : library.begin()->first) << ".."
                           << (library.empty() ? 0 : library.rbegin()->first) << "), node's last "
                           << last_seq << ", reference connected " << reference.client.connected()
                           << "\n"
                           << out.substr(0, 600);
}

} // namespace
} // namespace handd::testing
