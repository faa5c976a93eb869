// WelcomeQueue alone: gone sessions' builds dropped unbuilt, one peer's builds after another's.
// links: handd_server
#include <atomic>
#include <chrono>
#include <future>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "daemon/server/welcome_queue.hpp"

using handd::server::WelcomeQueue;
using namespace std::chrono_literals;

namespace {

// A build that waits until the test opens the gate, so that the jobs after it queue.
struct Gate {
    std::promise<void> entered, open;
    std::shared_future<void> opened{open.get_future().share()};
    WelcomeQueue::Job job() {
        return {[] { return false; },
                [this] {
                    entered.set_value();
                    opened.wait();
                }};
    }
};

bool waitFor(const std::function<bool()>& done) {
    for (int i = 0; i < 1000 && !done(); ++i)
        std::this_thread::sleep_for(5ms);
    return done();
}

} // namespace

TEST(WelcomeQueue, AGoneSessionsBuildIsDroppedUnbuilt) {
    WelcomeQueue q;
    Gate gate;
    q.submit("uid 0", gate.job());
    gate.entered.get_future().wait();
    std::atomic<bool> gone{false};
    std::atomic<int> builds{0};
    q.submit("loopback", {[&gone] { return gone.load(); }, [&builds] { ++builds; }});
    q.submit("loopback", {[] { return false; }, [&builds] { builds += 10; }});
    gone = true; // closed while its turn had not come
    gate.open.set_value();
    ASSERT_TRUE(waitFor([&] { return q.built() == 2; }));
    EXPECT_EQ(builds.load(), 10);
    EXPECT_EQ(q.skipped(), 1u);
    EXPECT_EQ(q.waiting(), 0u);
}

// Hello-and-close from one peer while a build runs: its dead jobs do not pile up, each new one
// drops those gone before it.
TEST(WelcomeQueue, APeerThatConnectsAndLeavesKeepsNoPileOfJobs) {
    WelcomeQueue q;
    Gate gate;
    q.submit("uid 0", gate.job());
    gate.entered.get_future().wait();
    std::atomic<int> builds{0};
    for (int i = 0; i < 10000; ++i) {
        auto gone = std::make_shared<std::atomic<bool>>(false);
        q.submit("loopback", {[gone] { return gone->load(); }, [&builds] { ++builds; }});
        *gone = true;
    }
    EXPECT_EQ(q.waiting(), 1u); // the newest, gone since it was queued
    EXPECT_EQ(q.skipped(), 9999u);
    gate.open.set_value();
    ASSERT_TRUE(waitFor([&] { return q.skipped() == 10000; }));
    EXPECT_EQ(builds.load(), 0);
    EXPECT_EQ(q.built(), 1u);
}

// A peer with many builds waiting has them taken one in turn with every other peer's: the
// operator's Welcome is not behind a flood's.
TEST(WelcomeQueue, PeersTakeTurns) {
    WelcomeQueue q;
    Gate gate;
    q.submit("loopback", gate.job());
    gate.entered.get_future().wait();
    std::mutex m;
    std::vector<std::string> order;
    auto job = [&](std::string name) {
        return WelcomeQueue::Job{[] { return false; },
                                 [&m, &order, name] {
                                     std::lock_guard lock(m);
                                     order.push_back(name);
                                 }};
    };
    for (int i = 0; i < 5; ++i)
        q.submit("loopback", job("flood"));
    q.submit("uid 0", job("operator"));
    gate.open.set_value();
    ASSERT_TRUE(waitFor([&] { return q.built() == 7; }));
    ASSERT_EQ(order.size(), 6u);
    // One of the flood's, queued first, then the operator's before the other four.
    EXPECT_EQ(order[0], "flood");
    EXPECT_EQ(order[1], "operator");
    for (std::size_t i = 2; i < order.size(); ++i)
        EXPECT_EQ(order[i], "flood");
}

TEST(WelcomeQueue, StopDropsWhatWaitsAndRefusesMore) {
    WelcomeQueue q;
    Gate gate;
    q.submit("loopback", gate.job());
    gate.entered.get_future().wait();
    std::atomic<int> builds{0};
    q.submit("loopback", {[] { return false; }, [&builds] { ++builds; }});
    std::thread stopper([&q] { q.stop(); });
    std::this_thread::sleep_for(50ms);
    gate.open.set_value();
    stopper.join();
    q.submit("loopback", {[] { return false; }, [&builds] { ++builds; }});
    EXPECT_EQ(builds.load(), 0);
    EXPECT_EQ(q.waiting(), 0u);
}
