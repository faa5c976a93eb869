// Google Benchmark of the model step: free hand, 15 sensors in contact, 100 to 10,000 objects.
#include <benchmark/benchmark.h>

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

BENCHMARK(free15)->Name("ModelStep/free15");
BENCHMARK(contact15)->Name("ModelStep/contact15");
BENCHMARK(contact15x2)->Name("ModelStep/contact15x2");
BENCHMARK(objects100)->Name("ModelStep/objects100");
BENCHMARK(objects1000)->Name("ModelStep/objects1000");
BENCHMARK(objects10000)->Name("ModelStep/objects10000");
BENCHMARK(contact15Scene10000)->Name("ModelStep/contact15_scene10000");

} // namespace
} // namespace handd::model::bench

BENCHMARK_MAIN();
