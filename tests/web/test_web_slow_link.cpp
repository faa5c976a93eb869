// Over a 2 Mbit/s link (a network namespace whose loopback tc's tbf limits) handd-web's viewers
// get fresh frames, not a backlog: the page's subscription (acked, 60 Hz) and a Foxglove one
// (every frame, paced by TCP's acks alone); and SendPace, that pacing, on model links.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <vector>

#include <nlohmann/json.hpp>

#include "clients/web/core/send_pace.hpp"
#include "tests/web/web_fixture.hpp"

namespace handd::testing {
namespace {

constexpr std::int64_t kMs = 1'000'000;

struct PacedRun {
    int written = 0;             // messages written after the first second
    std::int64_t worst_wait = 0; // of those, the longest wait behind others in the link
    std::uint32_t window = 0;
};

// A source of one 6.3 kB message a millisecond, written whenever SendPace lets it (looked at
// every millisecond), through a link that carries one message at a time: `transmit` each,
// then `round_trip` until the ack.
PacedRun paced(std::int64_t transmit, std::int64_t round_trip, int seconds) {
    web::SendPace pace;
    struct Ack {
        std::int64_t when, written;
        std::uint64_t end;
    };
    std::vector<Ack> acks; // in order
    std::uint64_t acked = 0, end = 0;
    std::int64_t link_free = 0;
    PacedRun run;
    for (std::int64_t now = 0; now < seconds * 1000 * kMs; now += kMs) {
        while (!acks.empty() && acks.front().when <= now) {
            const Ack a = acks.front();
            acked = a.end;
            if (a.written >= 1000 * kMs)
                run.worst_wait =
                    std::max(run.worst_wait, a.when - a.written - transmit - round_trip);
            acks.erase(acks.begin());
        }
        if (!pace.mayWrite(acked, now))
            continue;
        end += 6300;
        pace.wrote(end, now);
        link_free = std::max(link_free, now) + transmit;
        acks.push_back(Ack{link_free + round_trip, now, end});
        run.written += now >= 1000 * kMs;
    }
    run.window = pace.window();
    return run;
}

TEST(SendPace, ASlowLinkHasOneMessageOnItsWay) {
    const PacedRun slow = paced(25 * kMs, kMs / 5, 3);
    EXPECT_EQ(slow.window, 1u);
    EXPECT_GE(slow.written, 2000 / 27) << "the link kept busy";
    EXPECT_EQ(slow.worst_wait, 0) << "no message waited behind another";
}

TEST(SendPace, AFarFastLinkKeepsItsRate) {
    const PacedRun far = paced(kMs / 10, 100 * kMs, 3);
    EXPECT_EQ(far.window, web::SendPace::kMaxOnTheirWay);
    EXPECT_GE(far.written, 2 * 60)
        << "64 on their way a 100 ms round trip: the source's 1000 a second";
    EXPECT_EQ(far.worst_wait, 0);
}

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
    std::printf("2 Mbit/s, two viewers: %s\n", j.dump().c_str());
    // A 6.3 kB frame takes 25 ms at 2 Mbit/s (with the headers tbf counts), and the two viewers
    // share the link: each frame waits for the other viewer's on its way, then goes.
    constexpr double kTransmitMs = 6300.0 * 8 / 2e6 * 1e3 * 1040 / 1000;
    for (const char* viewer : {"page", "foxglove"}) {
        const auto& v = j[viewer];
        EXPECT_GE(v["frames"].get<int>(), 10) << viewer << ": " << out;
        // Unpaced, the 1 kHz stream would queue seconds of frames in the socket; paced by a
        // fixed 16 KiB of the kernel's queue (two or three frames), p99 was 97-120 ms. One frame
        // on its way per viewer: its own transmit time and the other viewer's (37-68 ms). A
        // backlog ages every frame; p90, not p99: of some 90 frames a viewer gets in 5 s, p99 is
        // the oldest one or two, which one stall of handd, the gateway or node on a loaded host
        // makes so (132 and 139 ms once beside two browser tests, p90 63 and 54 ms).
        EXPECT_LT(v["p90_ms"].get<double>(), 3 * kTransmitMs + 10.0) << viewer << ": " << out;
    }
}

} // namespace
} // namespace handd::testing
