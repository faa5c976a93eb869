// Google Benchmark of the model step (free hand, contacts, 100 to 10,000 objects) and its pass.
#include <benchmark/benchmark.h>

#include "model/broad_phase.hpp"
#include "model/hand.hpp"
#include "model/posture.hpp"
#include "model_cases.hpp"

namespace handd::model::bench {
namespace {

void run(benchmark::State& bs, Bench b) {
    for (auto _ : bs) {
        b.step();
        benchmark::DoNotOptimize(b.result.hands[0].sensors.data());
    }
    bs.counters["sensors_touching"] = b.sensorsTouching();
}

void free15(benchmark::State& bs) {
    run(bs, bench::free15());
}
void contact15(benchmark::State& bs) {
    run(bs, bench::contact15());
}
void objects100(benchmark::State& bs) {
    run(bs, bench::objects100());
}
void objects1000(benchmark::State& bs) {
    run(bs, bench::objects1000());
}
void objects10000(benchmark::State& bs) {
    run(bs, bench::objects10000());
}
void contact15x2(benchmark::State& bs) {
    run(bs, bench::contact15x2());
}
void contact15Scene10000(benchmark::State& bs) {
    run(bs, bench::contact15Scene10000());
}

// contact15's posture pass alone, with what the step hands it (the measured posture with its
// turns and roots, the targets, the measured depths), for each of the two sway positions in
// turn: the step's time less this is the rest of the step, so that a change to one part can
// be told from a change to the other.
struct PassInputs {
    Bench bench;
    SceneView scene; // the step's: nearScene() of the bench's state
    struct Tick {
        JointAngles measured{};
        HandPose pose;
        JointTurnCache turns;
        FingerRoots roots;
        std::array<double, kMaxSensors> depth{};
        std::array<PostureTarget, kMaxSensors> targets{};
    };
    std::array<Tick, 2> ticks;
    JointAngles corrected{};
    HandPose corrected_pose;
    PostureOutcome outcome;

    explicit PassInputs(Bench b)
        : bench(std::move(b)) {
        const HandGeometry& hand = bench.model.hands[0];
        for (Tick& t : ticks) {
            bench.step();
            const HandResult& r = bench.result.hands[0];
            t.measured = r.measured_angles;
            forwardKinematics(hand, bench.state.hands[0].world_from_wrist, t.measured, t.pose,
                              t.turns, t.roots);
            // The objects stand still (kt = kr = 0): each tick's scene is the same.
            scene = nearScene(bench.state);
            for (int s = 0; s < hand.sensor_count; ++s) {
                const auto i = static_cast<std::size_t>(s);
                t.depth[i] = penetrationIn(scene, t.pose.sensor_centre[i], hand.sensors[i].radius);
                t.targets[i].state = r.sensors[i].state;
                t.targets[i].object = r.sensors[i].object;
                t.targets[i].corrected_centre = r.sensors[i].corrected_centre;
            }
        }
    }
    void correct(const Tick& t) {
        const HandGeometry& hand = bench.model.hands[0];
        const auto n = static_cast<std::size_t>(hand.sensor_count);
        correctPostureFrom(hand, t.pose, t.measured, scene,
                           std::span<const PostureTarget>(t.targets.data(), n),
                           bench.model.params.tangency_tolerance, corrected, corrected_pose,
                           outcome, &t.turns, &t.roots, std::span<const double>(t.depth.data(), n));
    }
};

void pass15(benchmark::State& bs) {
    PassInputs p(bench::contact15());
    std::size_t i = 0;
    for (auto _ : bs) {
        p.correct(p.ticks[i]);
        i ^= 1;
        benchmark::DoNotOptimize(p.corrected.data());
    }
}

BENCHMARK(free15)->Name("ModelStep/free15");
BENCHMARK(contact15)->Name("ModelStep/contact15");
BENCHMARK(contact15x2)->Name("ModelStep/contact15x2");
BENCHMARK(objects100)->Name("ModelStep/objects100");
BENCHMARK(objects1000)->Name("ModelStep/objects1000");
BENCHMARK(objects10000)->Name("ModelStep/objects10000");
BENCHMARK(contact15Scene10000)->Name("ModelStep/contact15_scene10000");
BENCHMARK(pass15)->Name("PosturePass/contact15");

} // namespace
} // namespace handd::model::bench

BENCHMARK_MAIN();
