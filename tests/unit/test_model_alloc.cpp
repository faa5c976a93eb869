// The step allocates nothing: a counting global allocator around many ticks of a busy script.
// links: handd_scenarios
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "tests/unit/scenario_runner.hpp"

namespace {
std::atomic<long> g_allocations{0};
}

// GCC sees the replaced operators inline and takes our own malloc/free pairing for a
// mismatch; the pairing is the point of the replacement.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

void* operator new(std::size_t size) {
    g_allocations.fetch_add(1, std::memory_order_relaxed);
    if (void* p = std::malloc(size == 0 ? 1 : size)) {
        return p;
    }
    throw std::bad_alloc();
}
void* operator new[](std::size_t size) {
    return operator new(size);
}
void operator delete(void* p) noexcept {
    std::free(p);
}
void operator delete[](void* p) noexcept {
    std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
    std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
    std::free(p);
}

namespace handd::model {
namespace {

TEST(ModelAllocation, CountingAllocatorSeesAllocations) {
    const long before = g_allocations.load();
    // Stored through a volatile so the optimiser may not elide the pair.
    static int* volatile probe = nullptr;
    probe = new int(3);
    delete probe;
    EXPECT_EQ(g_allocations.load() - before, 1);
}

TEST(ModelAllocation, StepAllocatesNothing) {
    for (const char* name : {"demo", "grasp-and-carry", "still-hand"}) {
        handd::testing::ScenarioRunner run(name);
        // Inputs are computed outside the counted region: the scripts may allocate.
        std::vector<TickInput> inputs(3000);
        for (std::size_t i = 0; i < inputs.size(); ++i) {
            inputs[i].time_s = static_cast<double>(i) / 1000.0;
            inputs[i].world_from_tracker = run.scenario->worldFromTracker(inputs[i].time_s);
            inputs[i].measured = run.scenario->angles(inputs[i].time_s);
        }
        int touching = 0;
        const long before = g_allocations.load();
        for (const TickInput& input : inputs) {
            step(run.model, run.state, input, run.result);
            touching += run.result.sensors[fingerSensorIndex(kIndex, 2)].state != SensorState::Free;
        }
        EXPECT_EQ(g_allocations.load() - before, 0) << name;
        EXPECT_GT(touching, 100) << name; // the counted ticks did real contact work
    }
}

} // namespace
} // namespace handd::model
