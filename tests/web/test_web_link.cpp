// handd going away and coming back under a running gateway: viewers are told it is down (a
// Foxglove warning status), nothing of the dead daemon stays latched, and a daemon back with
// fewer hands has its missing hand deleted from /handd/scene.
#include <chrono>
#include <memory>
#include <set>
#include <string>
#include <thread>

#include <foxglove/scene_update.pb.h>
#include <nlohmann/json.hpp>
#include <stdlib.h>
#include <unistd.h>

#include "tests/web/web_fixture.hpp"

namespace handd::testing {
namespace {

using nlohmann::json;

// A folder for a socket path that outlives the daemons listening on it.
struct SocketDir {
    SocketDir() {
        char tmpl[] = "/tmp/handd-web-link-XXXXXX";
        if (mkdtemp(tmpl) != nullptr)
            path = tmpl;
    }
    ~SocketDir() {
        ::unlink((path + "/handd.sock").c_str());
        ::rmdir(path.c_str());
    }
    std::string socket() const { return path + "/handd.sock"; }
    std::string path;
};

// handd on the shared socket too (with `extra` for its devices).
std::unique_ptr<DaemonProcess> daemonOn(const SocketDir& dir, std::vector<std::string> extra = {}) {
    extra.insert(extra.end(), {"--listen", "unix:" + dir.socket()});
    return std::make_unique<DaemonProcess>(extra);
}

// The next text message matching `op` (and, when given, the status id), within `timeout`.
bool nextOp(WsClient& c, const std::string& op, json& out, std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    WsClient::Message m;
    while (std::chrono::steady_clock::now() < deadline) {
        if (!c.read(m, std::chrono::milliseconds(200))) {
            if (c.closed())
                return false;
            continue;
        }
        if (!m.text)
            continue;
        const json j = json::parse(m.data, nullptr, false);
        if (j.is_object() && j.value("op", "") == op) {
            out = j;
            return true;
        }
    }
    return false;
}

TEST(WebLink, WhileHanddIsDownViewersAreToldAndNothingStaleIsLatched) {
    SocketDir dir;
    auto daemon = daemonOn(dir);
    GatewayProcess gateway("unix:" + dir.socket());
    WsClient watching(gateway.port());
    watching.sendText(subscribeJson({{5, kStatusChannel, 0}, {3, kWelcomeChannel, 0}}));
    MessageData d;
    ASSERT_TRUE(nextData(watching, 5, d, std::chrono::seconds(15))) << gateway.log();

    daemon.reset(); // handd gone
    json status;
    ASSERT_TRUE(nextOp(watching, "status", status, std::chrono::seconds(10))) << gateway.log();
    EXPECT_EQ(status.value("level", -1), 1);
    EXPECT_EQ(status.value("id", ""), "handd-link");
    EXPECT_NE(status.value("message", "").find("handd is down"), std::string::npos) << status;

    // A viewer that comes meanwhile is told at once, and given no dead daemon's Status or
    // Welcome (the latched ones come on subscribing, when there are any).
    WsClient late(gateway.port());
    ASSERT_TRUE(nextOp(late, "status", status, std::chrono::seconds(5))) << gateway.log();
    EXPECT_EQ(status.value("level", -1), 1);
    EXPECT_EQ(status.value("id", ""), "handd-link");
    late.sendText(subscribeJson({{5, kStatusChannel, 0}, {3, kWelcomeChannel, 0}}));
    EXPECT_FALSE(nextData(late, 5, d, std::chrono::milliseconds(2500))) << "a stale Status";
    EXPECT_FALSE(nextData(late, 3, d, std::chrono::milliseconds(500))) << "a stale Welcome";

    // handd back on the same socket: the warning is removed, Status and Welcome come again.
    daemon = daemonOn(dir);
    // In the order the gateway hears them: the new Welcome, the link up, a Status.
    bool removed = false;
    int welcomes = 0, statuses = 0;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    WsClient::Message m;
    while ((!removed || welcomes == 0 || statuses == 0) &&
           std::chrono::steady_clock::now() < deadline) {
        if (!late.read(m, std::chrono::milliseconds(200)))
            continue;
        if (m.text) {
            const json j = json::parse(m.data, nullptr, false);
            if (j.is_object() && j.value("op", "") == "removeStatus") {
                EXPECT_EQ(j.value("statusIds", json()), json::array({"handd-link"}));
                removed = true;
            }
        } else if (messageData(m, d) && d.subscription == 3) {
            v1::Welcome welcome;
            EXPECT_TRUE(welcome.ParseFromString(d.payload));
            ++welcomes;
        } else if (messageData(m, d) && d.subscription == 5) {
            v1::Status live;
            ASSERT_TRUE(live.ParseFromString(d.payload));
            EXPECT_EQ(live.devices_size(), 2);
            ++statuses;
        }
    }
    EXPECT_TRUE(removed) << gateway.log();
    EXPECT_GE(welcomes, 1) << gateway.log();
    EXPECT_GE(statuses, 1) << gateway.log();
    // A viewer that comes now is told nothing of the outage.
    WsClient fresh(gateway.port());
    EXPECT_FALSE(nextOp(fresh, "status", status, std::chrono::milliseconds(1000))) << status;
}

// Two hands, then handd back with one: an update deletes "hand1" by id (MATCHING_ID), and
// draws "hand0" alone.
TEST(WebLink, AHandThatIsGoneIsDeletedFromTheScene) {
    SocketDir dir;
    auto daemon =
        daemonOn(dir, {"--glove", "sim:demo-two-hands", "--tracker", "sim:demo-two-hands"});
    GatewayProcess gateway("unix:" + dir.socket());
    WsClient c(gateway.port());
    c.sendText(subscribeJson({{4, kSceneChannel, 0}}));
    const auto ids = [](const foxglove::SceneUpdate& u) {
        std::set<std::string> out;
        for (const auto& e : u.entities())
            out.insert(e.id());
        return out;
    };
    MessageData d;
    foxglove::SceneUpdate update;
    ASSERT_TRUE(nextData(c, 4, d)) << gateway.log();
    ASSERT_TRUE(update.ParseFromString(d.payload));
    EXPECT_EQ(ids(update), (std::set<std::string>{"hand0", "hand1", "objects"}));
    EXPECT_EQ(update.deletions_size(), 0); // both hands there: nothing to delete

    daemon.reset();
    daemon = daemonOn(dir); // sim:roll-sphere, one hand
    bool one_hand = false;
    for (int i = 0; i < 2000 && !one_hand; ++i) {
        ASSERT_TRUE(nextData(c, 4, d, std::chrono::seconds(15))) << gateway.log();
        ASSERT_TRUE(update.ParseFromString(d.payload));
        one_hand = ids(update) == std::set<std::string>{"hand0", "objects"};
    }
    ASSERT_TRUE(one_hand) << gateway.log();
    ASSERT_EQ(update.deletions_size(), 1);
    EXPECT_EQ(update.deletions(0).type(), foxglove::SceneEntityDeletion::MATCHING_ID);
    EXPECT_EQ(update.deletions(0).id(), "hand1");
    // Of the frame's tick: the stale hand1 entities, earlier, are the ones it deletes.
    EXPECT_EQ(update.deletions(0).timestamp().seconds(), update.entities(0).timestamp().seconds());
    EXPECT_EQ(update.deletions(0).timestamp().nanos(), update.entities(0).timestamp().nanos());
    // And in the next update too: a viewer that skipped this one still gets it.
    ASSERT_TRUE(nextData(c, 4, d)) << gateway.log();
    ASSERT_TRUE(update.ParseFromString(d.payload));
    ASSERT_EQ(update.deletions_size(), 1);
    EXPECT_EQ(update.deletions(0).id(), "hand1");
}

} // namespace
} // namespace handd::testing
