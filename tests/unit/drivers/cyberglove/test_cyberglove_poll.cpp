// The CyberGlove link in poll mode against hand-built replies: G no faster than the rate.
// links: handd_drivers_cyberglove
#include <array>
#include <chrono>
#include <deque>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "drivers/common/command_io.hpp"
#include "drivers/cyberglove/cyberglove_control.hpp"
#include "tests/unit/harness/scripted_stream.hpp"

using namespace handd::drivers;
using namespace handd::drivers::cyberglove;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

namespace {

// A CyberGlove II with 18 sensors as docs/devices.md gives its binary replies: "?" letter
// value 0x00 to a query, letter 0x00 to a set, and to G the record: 'G', the sensor bytes
// (1..254), 0x00. It answers at once and keeps the time of every G.
class ScriptedGlove final : public handd::testing::ScriptedStream {
public:
    std::vector<Clock::time_point> polls;

    ScriptedGlove()
        : ScriptedStream(1ms) {}

private:
    void onWrite(const Bytes& b) override {
        if (b == Bytes{'?', 'G'})
            answer({'?', 'G', 3, 0}); // connected and initialised
        else if (b == Bytes{'?', 'S'})
            answer({'?', 'S', 18, 0});
        else if (b == Bytes{'?', 'R'})
            answer({'?', 'R', 1, 0});
        else if (b == Bytes{'?', 'P'})
            answer({'?', 'P', 0, 0, 0, 0});
        else if (!b.empty() && (b[0] == 'N' || b[0] == 'M' || b[0] == 'D' || b[0] == 'U'))
            answer({b[0], 0});
        else if (b == Bytes{'G'}) {
            polls.push_back(Clock::now());
            Bytes record{'G'};
            record.insert(record.end(), 18, 100);
            record.push_back(0);
            answer(record);
        }
    }
};

// What the device runner does while streaming: beforeRead, a read, the bytes to the link.
int pollFor(int rate_hz, std::chrono::milliseconds run, ScriptedGlove& glove) {
    DeviceHealth health;
    LinkContext ctx{health};
    GloveEmitter emitter;
    int samples = 0;
    emitter.setSink([&](const GloveSample&) { ++samples; });
    LinkConfig config;
    config.channels = 18;
    config.poll = true;
    config.rate_hz = rate_hz;
    const auto link = makeLink(config, emitter);
    link->begin(glove, ctx);
    const auto until = Clock::now() + run;
    std::array<std::byte, 256> buffer{};
    while (Clock::now() < until) {
        link->beforeRead(glove, ctx);
        const std::size_t n = glove.read(buffer, 10ms);
        link->consume(std::span(reinterpret_cast<const std::uint8_t*>(buffer.data()), n), 0, ctx);
    }
    return samples;
}

} // namespace

// drivers.md: "Poll mode sends G no faster than the rate". The audit measured 52, 107 and
// 160 polls a second at rate 50, 100 and 150 (each wait rounded down to a whole ms). Between
// the first and the last poll, n polls take at least (n - 1) periods; and on a schedule of
// fixed slots the rate is kept without drifting slower.
TEST(CyberGlovePoll, PollsNeverRunAheadOfTheRateNorFallBehindIt) {
    for (int rate : {50, 100, 150}) {
        ScriptedGlove glove;
        const int samples = pollFor(rate, 1000ms, glove);
        ASSERT_GE(glove.polls.size(), 2u) << "rate " << rate;
        const auto period = std::chrono::nanoseconds(1'000'000'000 / rate);
        const auto span = glove.polls.back() - glove.polls.front();
        const auto periods = static_cast<std::size_t>(span / period);
        EXPECT_LE(glove.polls.size() - 1, periods)
            << "rate " << rate << ": " << glove.polls.size() << " polls in "
            << std::chrono::duration<double>(span).count() << " s";
        // Not much slower either: the floor is loose for a loaded machine (a thread
        // descheduled for a period loses its slots), so it catches a schedule that loses
        // polls wholesale (a slot missed every time: 50 %), not a slight drift.
        EXPECT_GE(glove.polls.size(), static_cast<std::size_t>(rate * 80 / 100)) << "rate " << rate;
        EXPECT_GE(samples + 1, static_cast<int>(glove.polls.size())) << "rate " << rate;
    }
}
