// The same hand motion at any glove, tracker and tick rate gives the same sensor states (up to
// one device period at transitions) and the same object motion (within 1 mm and 2 degrees).
// links: handd_sim
// shards: 3
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <tuple>
#include <vector>

#include "model/motion.hpp"
#include "tests/unit/harness/model_harness.hpp"

namespace handd::model {
namespace {

using handd::testing::DeviceRunner;
using Rates = DeviceRunner::Rates;

// Every sensor's state every 2 ms of model time (a tick of the slowest loop, 500 Hz), and the
// objects' poses at the end.
struct Trace {
    Rates rates;
    std::vector<std::array<SensorState, kFingerSensors>> states;
    std::vector<Pose> final_poses;
};

constexpr double kSample = 0.002;

Trace play(std::string_view scenario, Rates rates, const Params& params) {
    DeviceRunner run(scenario, Mode::Contact, rates);
    const Mode mode = run.model.params.mode;
    run.model.params = params;
    run.model.params.mode = mode;
    Trace trace;
    trace.rates = rates;
    const double end = run.scenario->duration();
    const auto per_sample = static_cast<std::uint64_t>(std::llround(kSample * rates.tick_hz));
    while (run.time() < end) {
        run.tick();
        if (run.ticks % per_sample == 0) {
            std::array<SensorState, kFingerSensors> s{};
            for (int i = 0; i < kFingerSensors; ++i) {
                s[static_cast<std::size_t>(i)] =
                    run.result.hands[0].sensors[static_cast<std::size_t>(i)].state;
            }
            trace.states.push_back(s);
        }
    }
    for (const Object& o : run.state.objects) {
        trace.final_poses.push_back(o.world_from_object);
    }
    return trace;
}

// Does sensor i change state in `t` within `window` samples of sample k?
bool changesNear(const Trace& t, std::size_t k, std::size_t i, std::size_t window) {
    const std::size_t lo = k > window ? k - window : 1;
    const std::size_t hi = std::min(t.states.size() - 1, k + window);
    for (std::size_t j = lo; j <= hi; ++j) {
        if (t.states[j][i] != t.states[j - 1][i]) {
            return true;
        }
    }
    return false;
}

// The frames whose states differ, and are not within one device period (plus a tick of each
// loop) of a transition in either run, for every sensor.
int disagreements(const Trace& a, const Trace& b) {
    // The scenarios played here keep the wrist still, so only the glove's period counts.
    const double period = 1.0 / std::min(a.rates.glove_hz, b.rates.glove_hz) +
                          1.0 / a.rates.tick_hz + 1.0 / b.rates.tick_hz;
    const auto window = static_cast<std::size_t>(std::ceil(period / kSample));
    const std::size_t n = std::min(a.states.size(), b.states.size());
    int bad = 0;
    for (std::size_t k = 0; k < n; ++k) {
        for (std::size_t i = 0; i < static_cast<std::size_t>(kFingerSensors); ++i) {
            if (a.states[k][i] != b.states[k][i] && !changesNear(a, k, i, window) &&
                !changesNear(b, k, i, window)) {
                ++bad;
            }
        }
    }
    return bad;
}

// The scenario, and a tick rate: every glove rate is played at that tick rate and compared
// with the daemon's defaults (glove 100 Hz, tracker 120 Hz, loop 1 kHz).
class RateIndependence : public ::testing::TestWithParam<std::tuple<std::string_view, double>> {};

TEST_P(RateIndependence, StatesAndFinalPosesAgreeAtEveryGloveRate) {
    const auto [scenario, tick_hz] = GetParam();
    const Params params; // the defaults: mu over tau = 50 ms
    const Trace reference = play(scenario, Rates{}, params);
    for (double glove_hz : {50.0, 100.0, 150.0, 500.0}) {
        SCOPED_TRACE("glove " + std::to_string(glove_hz) + " Hz, loop " + std::to_string(tick_hz) +
                     " Hz");
        const Trace trace = play(scenario, Rates{glove_hz, 120.0, tick_hz}, params);
        EXPECT_EQ(disagreements(reference, trace), 0);
        ASSERT_EQ(trace.final_poses.size(), reference.final_poses.size());
        for (std::size_t o = 0; o < trace.final_poses.size(); ++o) {
            const Pose& p = trace.final_poses[o];
            const Pose& q = reference.final_poses[o];
            EXPECT_LT(glm::length(p.position - q.position), 0.001) << "object " << o;
            EXPECT_LT(
                glm::length(vectorFromRotation(p.orientation * glm::conjugate(q.orientation))),
                2.0 * M_PI / 180.0)
                << "object " << o;
        }
    }
}

INSTANTIATE_TEST_SUITE_P(
    Scenarios, RateIndependence,
    ::testing::Combine(::testing::Values("roll-sphere", "press-release", "slide-sphere"),
                       ::testing::Values(500.0, 1000.0, 2000.0)),
    [](const auto& param_info) {
        std::string name(std::get<0>(param_info.param));
        for (char& c : name) {
            c = c == '-' ? '_' : c;
        }
        return name + "_" + std::to_string(static_cast<int>(std::get<1>(param_info.param))) + "Hz";
    });

// A loop that falls behind skips deadlines (the live source): a 150 ms gap in the ticks
// during the roll must not read as a 150 ms jump in 50 ms and make the tips slide.
TEST(RateIndependence, ALateLoopDoesNotMakeTheContactsSlide) {
    DeviceRunner run("roll-sphere", Mode::Contact, Rates{});
    run.runUntil(1.2);
    const Quat before = run.state.objects[0].world_from_object.orientation;
    int held = 0, ticks = 0;
    for (double stall_at : {1.5, 1.8, 2.1}) {
        while (run.time() < stall_at) {
            run.tick();
            ++ticks;
            held += run.result.hands[0].sensors[fingerSensorIndex(kIndex, 2)].state ==
                        SensorState::Contact &&
                    run.result.hands[0].sensors[fingerSensorIndex(kThumb, 2)].state ==
                        SensorState::Contact;
        }
        run.stall(0.15);
    }
    run.runUntil(2.5);
    DeviceRunner smooth("roll-sphere", Mode::Contact, Rates{});
    smooth.runUntil(2.5);
    const auto angle = [&](const DeviceRunner& r) {
        return glm::length(vectorFromRotation(r.state.objects[0].world_from_object.orientation *
                                              glm::conjugate(before)));
    };
    EXPECT_EQ(held, ticks);
    EXPECT_NEAR(angle(run), angle(smooth), 0.02 * angle(smooth));
}

// The paper's per-step µ, for contrast: the fast stroke of slide-sphere holds at one glove
// rate and slides at another, so the sphere ends elsewhere.
TEST(RateDependence, ThePerStepMuMakesTheFastStrokeDependOnTheGloveRate) {
    Params step;
    step.mu_over = MuOver::Step;
    const Trace slow = play("slide-sphere", Rates{50.0, 120.0, 1000.0}, step);
    const Trace fast = play("slide-sphere", Rates{500.0, 120.0, 1000.0}, step);
    EXPECT_GT(disagreements(slow, fast), 0);
}

} // namespace
} // namespace handd::model
