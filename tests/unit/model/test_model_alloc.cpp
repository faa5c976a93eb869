// The step allocates nothing and locks nothing: counting allocator and lock interposers.
// links: handd_sim
// shards: 2
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <mutex>
#include <new>
#include <shared_mutex>

#include <dlfcn.h>
#include <pthread.h>

#include "model/bounds.hpp"
#include "model/tracker_filter.hpp"
#include "tests/unit/harness/counting_allocator.hpp"
#include "tests/unit/harness/object_grid.hpp"
#include "tests/unit/harness/scenario_runner.hpp"

namespace {
using handd::testing::g_allocations;
std::atomic<long> g_locks{0};

// The real function behind an interposed one.
template <typename F> F real(const char* name) {
    return reinterpret_cast<F>(dlsym(RTLD_NEXT, name));
}
} // namespace

// Interposed: every lock taken through pthreads (std::mutex, std::shared_mutex and
// friends all end here) is counted, then taken for real.
extern "C" int pthread_mutex_lock(pthread_mutex_t* m) {
    static const auto next = real<int (*)(pthread_mutex_t*)>("pthread_mutex_lock");
    g_locks.fetch_add(1, std::memory_order_relaxed);
    return next(m);
}
extern "C" int pthread_mutex_trylock(pthread_mutex_t* m) {
    static const auto next = real<int (*)(pthread_mutex_t*)>("pthread_mutex_trylock");
    g_locks.fetch_add(1, std::memory_order_relaxed);
    return next(m);
}
extern "C" int pthread_rwlock_rdlock(pthread_rwlock_t* l) {
    static const auto next = real<int (*)(pthread_rwlock_t*)>("pthread_rwlock_rdlock");
    g_locks.fetch_add(1, std::memory_order_relaxed);
    return next(l);
}
extern "C" int pthread_rwlock_wrlock(pthread_rwlock_t* l) {
    static const auto next = real<int (*)(pthread_rwlock_t*)>("pthread_rwlock_wrlock");
    g_locks.fetch_add(1, std::memory_order_relaxed);
    return next(l);
}
extern "C" int pthread_spin_lock(pthread_spinlock_t* l) {
    static const auto next = real<int (*)(pthread_spinlock_t*)>("pthread_spin_lock");
    g_locks.fetch_add(1, std::memory_order_relaxed);
    return next(l);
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

TEST(ModelLocks, InterposersSeeLocks) {
    std::mutex m;
    std::shared_mutex rw;
    const long before = g_locks.load();
    m.lock();
    m.unlock();
    rw.lock_shared();
    rw.unlock_shared();
    rw.lock();
    rw.unlock();
    EXPECT_EQ(g_locks.load() - before, 3);
}

TEST(ModelAllocation, StepAllocatesNothingAndTakesNoLock) {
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
        const long locks_before = g_locks.load();
        const long before = g_allocations.load();
        for (const TickInput& input : inputs) {
            step(run.model, run.state, input, run.result);
            touching += run.result.hands[0].sensors[fingerSensorIndex(kIndex, 2)].state !=
                        SensorState::Free;
        }
        EXPECT_EQ(g_allocations.load() - before, 0) << name;
        EXPECT_EQ(g_locks.load() - locks_before, 0) << name;
        EXPECT_GT(touching, 100) << name; // the counted ticks did real contact work
    }
}

// A scene at the scene limit (16,384 objects, a grid of the three shapes) under a hand that
// sweeps across it, then under two hands, the second a left hand sweeping 0.8 m beside the
// first: the broad phase's candidates change every few ticks, within the storage makeState
// reserved.
TEST(ModelAllocation, StepOnALargeSceneAllocatesNothingAndTakesNoLock) {
    for (const int hands : {1, 2}) {
        SCOPED_TRACE(hands);
        std::vector<Object> objects = handd::testing::objectGrid(128, 128);
        ASSERT_EQ(objects.size(), std::size_t{bounds::kMaxSceneObjects});
        Model model;
        model.hands[0] = HandGeometry::defaults(true);
        model.hands[1] = HandGeometry::defaults(true, Side::Left);
        model.hand_count = hands;
        State state = makeState(model, std::move(objects));
        TickResult result = makeResult(state);
        std::vector<std::array<TickInput, 2>> inputs(3000);
        for (std::size_t i = 0; i < inputs.size(); ++i) {
            const double t = static_cast<double>(i) / 1000.0;
            for (std::size_t h = 0; h < 2; ++h) {
                TickInput& input = inputs[i][h];
                input.time_s = t;
                input.world_from_tracker.position =
                    Vec3(0.2 * t + 0.8 * static_cast<double>(h), 0.05 * std::sin(3.0 * t), 0.0);
                for (int f = 0; f < kFingers; ++f) {
                    for (int k = 0; k < 3; ++k) {
                        input.measured[jointIndex(f, kFlex0 + k)] =
                            0.6 * (1.0 - std::cos(4.0 * t + f));
                    }
                }
            }
        }
        std::array<int, 2> touching{};
        int fewest = bounds::kMaxSceneObjects;
        int most = 0;
        const long locks_before = g_locks.load();
        const long before = g_allocations.load();
        for (const std::array<TickInput, 2>& input : inputs) {
            step(model, state,
                 std::span<const TickInput>(input.data(), static_cast<std::size_t>(hands)), result);
            for (int h = 0; h < hands; ++h) {
                const HandResult& hand = result.hands[static_cast<std::size_t>(h)];
                for (int s = 0; s < hand.sensor_count; ++s) {
                    touching[static_cast<std::size_t>(h)] +=
                        hand.sensors[static_cast<std::size_t>(s)].state != SensorState::Free;
                }
            }
            fewest = std::min(fewest, state.near_count);
            most = std::max(most, state.near_count);
        }
        EXPECT_EQ(g_allocations.load() - before, 0);
        EXPECT_EQ(g_locks.load() - locks_before, 0);
        for (int h = 0; h < hands; ++h) {
            EXPECT_GT(touching[static_cast<std::size_t>(h)], 1000) << "hand " << h;
        }
        EXPECT_LT(fewest, most) << "the candidates changed as the hands moved";
    }
}

// The tracker filter runs in the loop beside the step: it too allocates and locks nothing.
TEST(ModelAllocation, TrackerFilterAllocatesNothingAndTakesNoLock) {
    handd::testing::ScenarioRunner run("demo");
    std::vector<Pose> poses(3000);
    for (std::size_t i = 0; i < poses.size(); ++i)
        poses[i] = run.scenario->worldFromTracker(static_cast<double>(i) / 120.0);
    PoseFilter filter;
    const OneEuroSettings settings = oneEuroSettings(Params{});
    double moved = 0.0;
    const long locks_before = g_locks.load();
    const long before = g_allocations.load();
    for (std::size_t i = 0; i < poses.size(); ++i)
        moved +=
            filter.update(poses[i], static_cast<std::int64_t>(i) * 8'333'333, settings).position.x;
    EXPECT_EQ(g_allocations.load() - before, 0);
    EXPECT_EQ(g_locks.load() - locks_before, 0);
    EXPECT_NE(moved, 0.0);
}

} // namespace
} // namespace handd::model
