// Over a 2 Mbit/s link (a network namespace whose loopback tc's tbf limits) handd-web's viewers
// get fresh frames, not a backlog: the page's subscription (acked, 60 Hz) and a Foxglove one
// (every frame, paced by the socket's unsent bytes alone).
#include <nlohmann/json.hpp>

#include "tests/web/web_fixture.hpp"

namespace handd::testing {
namespace {

TEST(WebSlowLink, ViewersGetFreshFramesNotABacklog) {
    int status = 0;
    // Loopback's 64 KiB MTU would not fit tbf's bucket: 1500 as on a LAN.
    const std::string netns = runCommand("unshare -n sh -c 'ip link set lo up mtu 1500 && tc "
                                         "qdisc add dev lo root tbf rate 2mbit burst 16kb "
                                         "latency 50ms' 2>&1",
                                         status);
    if (status != 0)
        GTEST_SKIP() << "no network namespace with tc here: " << netns;
    std::string why;
    ASSERT_TRUE(nodeModules(why)) << why;
    const std::string out = runCommand(
        "unshare -n sh -c 'ip link set lo up mtu 1500 && tc qdisc add dev lo root tbf rate 2mbit "
        "burst 16kb latency 50ms && " +
            nodeCommand("slow_link.js") + " " HANDD_BIN " " HANDD_WEB_BIN " 5' 2>&1",
        status);
    ASSERT_EQ(status, 0) << out;
    const auto j =
        nlohmann::json::parse(out.substr(out.rfind('{', out.rfind("\"page\""))), nullptr, false);
    ASSERT_TRUE(j.is_object()) << out;
    for (const char* viewer : {"page", "foxglove"}) {
        const auto& v = j[viewer];
        // Frames came (a 6 kB frame takes 25 ms at 2 Mbit/s, two viewers share the link)...
        EXPECT_GE(v["frames"].get<int>(), 10) << viewer << ": " << out;
        // ...and fresh ones: unpaced, the 1 kHz stream would queue seconds of frames in the
        // socket (megabytes at 250 kB/s); paced, a frame waits for the one before it alone.
        EXPECT_LT(v["p90_ms"].get<double>(), 1000.0) << viewer << ": " << out;
    }
}

} // namespace
} // namespace handd::testing
