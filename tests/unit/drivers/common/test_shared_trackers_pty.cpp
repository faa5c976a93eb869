// A handd-fake Flock (two birds) and Fastrak (two stations), each opened once for two users.
// links: handd_drivers_flock handd_drivers_fastrak
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "drivers/common/tracker_sharing.hpp"
#include "drivers/fastrak/fastrak.hpp"
#include "drivers/flock/flock.hpp"
#include "tests/unit/harness/driver_harness.hpp"

using namespace handd;
using namespace handd::testing;
using drivers::DeviceState;
using drivers::TrackerSample;

namespace {

using Claim = drivers::SensorClaim (*)(std::string_view);
using Make = std::unique_ptr<drivers::TrackerDriver> (*)(std::string_view, std::span<const int>);

// Two consumers on one device through the sharing layer; counts the drivers it opened.
struct TwoConsumers {
    int opened = 0;
    std::vector<std::unique_ptr<drivers::TrackerDriver>> trackers;
    SampleLog<TrackerSample> logs[2];
    int sensor[2] = {0, 0}; // the sensor each consumer's spec asks for

    TwoConsumers(const std::string& spec1, const std::string& spec2, Claim claim, Make make) {
        std::vector<drivers::SensorRequest> requests;
        for (const std::string* spec : {&spec1, &spec2})
            requests.push_back({claim(*spec), [this, make](const std::string& s, auto sensors) {
                                    ++opened;
                                    return make(s, sensors);
                                }});
        sensor[0] = requests[0].claim.sensor;
        sensor[1] = requests[1].claim.sensor;
        trackers = drivers::openSharedTrackers(std::move(requests));
        for (std::size_t i = 0; i < 2; ++i)
            trackers[i]->start([this, i](const TrackerSample& s) { logs[i].add(s); });
    }
    ~TwoConsumers() {
        for (auto& t : trackers)
            t->stop();
    }
};

// The emulator's circle of sensor k (tools/handd_fake/motion.cpp): centre x 0.3 + 0.05 (k-1),
// radius 0.15 in x, y. How far a sample is from it, as |d^2 - r^2|.
double offCircle(const TrackerSample& s, int k) {
    const double dx = s.position[0] - 0.3 - 0.05 * (k - 1);
    return std::abs(dx * dx + s.position[1] * s.position[1] - 0.15 * 0.15);
}

// Every sample of each consumer is its sensor's and on its sensor's circle; most are off the
// other sensor's.
void eachFollowsItsOwnPath(TwoConsumers& c, double tolerance) {
    for (int i = 0; i < 2; ++i) {
        const int k = c.sensor[i];
        const int other = c.sensor[1 - i];
        const auto samples = c.logs[i].all();
        ASSERT_GT(samples.size(), 20u) << "sensor " << k;
        std::size_t off_the_other = 0;
        for (std::size_t n = 0; n < samples.size(); ++n) {
            EXPECT_EQ(samples[n].sensor, k) << "sample " << n;
            EXPECT_EQ(samples[n].seq, n + 1) << "sensor " << k;
            EXPECT_LT(offCircle(samples[n], k), tolerance) << "sensor " << k << " sample " << n;
            off_the_other += offCircle(samples[n], other) > 10 * tolerance;
        }
        EXPECT_GT(off_the_other, samples.size() / 2)
            << "sensor " << k << "'s samples fit sensor " << other << "'s path too";
    }
}

bool near(const TrackerSample& s, std::array<double, 3> p, double tolerance) {
    for (std::size_t i = 0; i < 3; ++i)
        if (std::abs(s.position[i] - p[i]) > tolerance)
            return false;
    return true;
}

// Held poses, one per sensor: each consumer ends at its own sensor's.
void eachEndsAtItsOwnPose(FakeProcess& fake, const std::string& device, TwoConsumers& c,
                          double tolerance) {
    const std::array<double, 3> poses[2] = {{0.41, -0.2, 0.05}, {-0.3, 0.25, 0.4}};
    for (int k = 1; k <= 2; ++k) {
        const auto& p = poses[k - 1];
        char line[160];
        std::snprintf(line, sizeof line, "%s pose %d %f %f %f 1 0 0 0", device.c_str(), k, p[0],
                      p[1], p[2]);
        fake.send(line);
    }
    for (int i = 0; i < 2; ++i)
        EXPECT_TRUE(waitFor(
            [&] {
                const auto s = c.logs[i].last();
                return s && near(*s, poses[c.sensor[i] - 1], tolerance);
            },
            2000ms))
            << "the consumer of sensor " << c.sensor[i] << " never reached its pose";
}

} // namespace

TEST(SharedTrackersPty, TwoBirdsOfOneFlockReachTwoConsumersFromOneOpening) {
    FakeProcess fake({"--flock=2"}, 1);
    const std::string port = "flock:" + fake.path("flock");
    TwoConsumers c(port + "?birds=2&bird=1&reset=none", port + "?reset=none&birds=2&bird=2",
                   &drivers::flock::claimSensor, &drivers::flock::makeTracker);
    EXPECT_EQ(c.opened, 1) << "the flock was opened once per consumer";
    ASSERT_TRUE(waitState(c.trackers[0]->health(), DeviceState::Streaming))
        << c.trackers[0]->health().lastError();
    EXPECT_EQ(&c.trackers[0]->health(), &c.trackers[1]->health());
    const std::size_t from[2] = {c.logs[0].size(), c.logs[1].size()};
    std::this_thread::sleep_for(600ms);
    EXPECT_GT(c.logs[0].size(), from[0] + 20);
    EXPECT_GT(c.logs[1].size(), from[1] + 20);
    // 14-bit words over 36 in: 0.11 mm steps, so |d^2 - r^2| stays under 2 r 0.2 mm.
    eachFollowsItsOwnPath(c, 6e-5);
    eachEndsAtItsOwnPose(fake, "flock", c, 4.0 / 32768 * 36 * 0.0254);
    EXPECT_EQ(c.trackers[0]->health().counters().errors, 0u);

    // One hand stops: its sink is done with, the other hand's bird streams on.
    c.trackers[0]->stop();
    const std::size_t stopped_at = c.logs[0].size(), other_at = c.logs[1].size();
    std::this_thread::sleep_for(200ms);
    EXPECT_EQ(c.logs[0].size(), stopped_at);
    EXPECT_GT(c.logs[1].size(), other_at + 5);
    EXPECT_EQ(c.trackers[1]->health().state(), DeviceState::Streaming);
}

TEST(SharedTrackersPty, TwoStationsOfOneFastrakReachTwoConsumersFromOneOpening) {
    FakeProcess fake({"--fastrak=2"}, 1);
    const std::string port = "fastrak:" + fake.path("fastrak");
    TwoConsumers c(port + "?station=2", port + "?station=1", &drivers::fastrak::claimSensor,
                   &drivers::fastrak::makeTracker);
    EXPECT_EQ(c.opened, 1) << "the Fastrak was opened once per consumer";
    ASSERT_TRUE(waitState(c.trackers[0]->health(), DeviceState::Streaming))
        << c.trackers[0]->health().lastError();
    EXPECT_EQ(&c.trackers[0]->health(), &c.trackers[1]->health());
    std::this_thread::sleep_for(600ms);
    eachFollowsItsOwnPath(c, 1e-6); // binary float32 inches: a few micrometres
    eachEndsAtItsOwnPose(fake, "fastrak", c, 1e-5);
    EXPECT_EQ(c.trackers[0]->health().counters().errors, 0u);
}
