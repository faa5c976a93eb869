// Refused connections against the real daemon: a connect flood beyond the per-peer limit holds
// only the few descriptors of the refusals being told (Limits.*, docs/protocol.md "Limits").
#include <algorithm>
#include <fstream>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <unistd.h>

#include "handd/client.hpp"
#include "tests/integration/daemon_process.hpp"
#include "tests/integration/raw_peer.hpp"

using namespace handd;
using namespace handd::testing;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

namespace {

std::string config(const std::string& name, const std::string& server_keys) {
    const std::string path = ::testing::TempDir() + name;
    std::ofstream(path) << "[server]\n" << server_keys;
    return path;
}

constexpr std::size_t kMaxRefusing = 16; // daemon/server/admission.hpp

} // namespace

// 300 connections past the per-peer limit, all held open by the peer: each used to hold a
// descriptor for its Goodbye's 500 ms linger, so the daemon's descriptors grew with the
// connect rate. Now at most kMaxRefusing are told why; the rest are reset at once.
TEST(Refusals, AConnectFloodHoldsOnlyTheRefusalsBeingTold) {
    raiseFileLimit();
    DaemonProcess d({"--config", config("refuse.toml", "max_clients_per_peer = 2\n")});
    std::vector<int> held;
    for (int i = 0; i < 2; ++i)
        held.push_back(connectTcp(d.port()));
    std::this_thread::sleep_for(300ms);
    const std::size_t base = fdCount(d.pid());
    std::vector<int> flood;
    std::size_t most = base;
    for (int i = 0; i < 300; ++i) {
        const int fd = connectTcp(d.port());
        if (fd >= 0)
            flood.push_back(fd);
        if (i % 10 == 0)
            most = std::max(most, fdCount(d.pid()));
    }
    for (int i = 0; i < 40; ++i) {
        most = std::max(most, fdCount(d.pid()));
        std::this_thread::sleep_for(5ms);
    }
    ASSERT_GE(flood.size(), 250u);
    // A little room for the daemon's own descriptors coming and going (timers, logs).
    EXPECT_LE(most, base + kMaxRefusing + 4) << "base " << base;
    std::size_t told = 0, unanswered = 0;
    for (int fd : flood) {
        const Ending e = awaitEnding(fd, Clock::now() + 5s);
        EXPECT_TRUE(e.closed);
        if (e.goodbye) {
            EXPECT_EQ(e.goodbye->reason(), v1::GOODBYE_REASON_SERVER_FULL);
            ++told;
        } else {
            ++unanswered;
        }
        close(fd);
    }
    EXPECT_GE(told, 1u);
    EXPECT_GE(unanswered, 1u);
    for (int fd : held)
        close(fd);
    // The daemon serves on, and counts what it closed unanswered.
    client::Client c;
    client::Options o;
    o.subscription.set_no_frames(true);
    c.connect(d.unix(), o);
    v1::Control status;
    status.mutable_status();
    const auto reply = c.control(status);
    ASSERT_TRUE(reply.ok());
    const auto& disconnects = reply.status().server().disconnects();
    ASSERT_TRUE(disconnects.contains("server_full_unanswered"));
    EXPECT_EQ(disconnects.at("server_full_unanswered"), unanswered);
}
