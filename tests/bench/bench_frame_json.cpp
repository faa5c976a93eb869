// CPU per frame of handlog's JSON: the fast Frame emitter against protobuf's reflection printer,
// on the full frames of the recorded roll-sphere run, and with the parse handlog does first;
// and the SceneChanged event of the largest scene through its emitter and through reflection.
#include <benchmark/benchmark.h>

#include "clients/handlog/json/frame_json.hpp"
#include "recording/session/session_recording.hpp"

namespace {

using namespace handd;

const std::vector<v1::Frame>& frames() {
    static const std::vector<v1::Frame> all = [] {
        recording::SessionRecordingReader reader(HANDD_TEST_DATA "/roll-sphere.hdr");
        std::vector<v1::Frame> out;
        v1::ServerMessage m;
        while (reader.next(m))
            if (m.has_frame())
                out.push_back(m.frame());
        return out;
    }();
    return all;
}

void BM_FrameJsonFast(benchmark::State& state) {
    const auto& all = frames();
    std::string out;
    std::size_t i = 0, bytes = 0;
    for (auto _ : state) {
        out.clear();
        handlog::appendFrameJson(all[i++ % all.size()], out);
        bytes += out.size();
        benchmark::DoNotOptimize(out.data());
    }
    state.counters["json_bytes"] =
        benchmark::Counter(static_cast<double>(bytes) / static_cast<double>(state.iterations()));
}
BENCHMARK(BM_FrameJsonFast);

void BM_FrameJsonReflection(benchmark::State& state) {
    const auto& all = frames();
    std::size_t i = 0;
    for (auto _ : state) {
        auto out = handlog::reflectionJson(all[i++ % all.size()]);
        benchmark::DoNotOptimize(out.data());
    }
}
BENCHMARK(BM_FrameJsonReflection);

// What handlog does with each frame it receives: parse the ServerMessage, print its Frame.
void BM_ParseAndFrameJsonFast(benchmark::State& state) {
    std::vector<std::string> wire;
    for (const auto& f : frames()) {
        v1::ServerMessage m;
        *m.mutable_frame() = f;
        wire.push_back(m.SerializeAsString());
    }
    v1::ServerMessage m;
    std::string out;
    std::size_t i = 0;
    for (auto _ : state) {
        const auto& bytes = wire[i++ % wire.size()];
        m.ParseFromArray(bytes.data(), static_cast<int>(bytes.size()));
        out.clear();
        handlog::appendJsonLine(m.frame(), out);
        benchmark::DoNotOptimize(out.data());
    }
}
BENCHMARK(BM_ParseAndFrameJsonFast);

// The event a load of the largest scene (16,384 objects) sends, as scene_storm.py loads it.
const v1::ServerMessage& largestSceneChanged() {
    static const v1::ServerMessage m = [] {
        v1::ServerMessage out;
        auto& c = *out.mutable_event()->mutable_scene_changed();
        out.mutable_event()->set_monotonic_ns(1'766'000'000'000'000'000);
        c.set_first_seq(123'456);
        for (int i = 0; i < 16384; ++i) {
            auto& o = *c.mutable_scene()->add_objects();
            o.set_id(i + 1);
            o.mutable_shape()->set_kind(v1::SHAPE_KIND_SPHERE);
            o.mutable_shape()->set_radius(0.02);
            auto& p = *o.mutable_world_from_object();
            p.mutable_position()->set_x(1.0 + 0.05 * (i % 32));
            p.mutable_position()->set_y(1.0 + 0.05 * (i / 32));
            p.mutable_position()->set_z(0.5);
            p.mutable_orientation()->set_w(1.0);
            o.set_mu_max(0.5);
        }
        return out;
    }();
    return m;
}

void BM_SceneChangedJsonFast(benchmark::State& state) {
    std::string out;
    for (auto _ : state) {
        out.clear();
        handlog::appendJsonLine(largestSceneChanged(), out);
        benchmark::DoNotOptimize(out.data());
    }
    state.counters["json_bytes"] = benchmark::Counter(static_cast<double>(out.size()));
}
BENCHMARK(BM_SceneChangedJsonFast)->Unit(benchmark::kMillisecond);

void BM_SceneChangedJsonReflection(benchmark::State& state) {
    for (auto _ : state) {
        auto out = handlog::reflectionJson(largestSceneChanged());
        benchmark::DoNotOptimize(out.data());
    }
}
BENCHMARK(BM_SceneChangedJsonReflection)->Unit(benchmark::kMillisecond);

} // namespace

BENCHMARK_MAIN();
