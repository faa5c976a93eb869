// The step names exactly the objects whose result changed: what a frame of deltas carries.
// links:
// shards: 2
#include <gtest/gtest.h>

#include <cstring>
#include <set>

#include "model/model.hpp"
#include "tests/unit/harness/grid_sweep.hpp"
#include "tests/unit/harness/object_grid.hpp"

namespace handd::model {
namespace {

// Bitwise, so that -0.0 after 0.0 is a change.
bool differ(const ObjectResult& a, const ObjectResult& b) {
    const auto bits = [](const ObjectResult& r) {
        std::array<double, 13> v{r.world_from_object.position.x,
                                 r.world_from_object.position.y,
                                 r.world_from_object.position.z,
                                 r.world_from_object.orientation.w,
                                 r.world_from_object.orientation.x,
                                 r.world_from_object.orientation.y,
                                 r.world_from_object.orientation.z,
                                 r.linear_increment.x,
                                 r.linear_increment.y,
                                 r.linear_increment.z,
                                 r.angular_increment.x,
                                 r.angular_increment.y,
                                 r.angular_increment.z};
        return v;
    };
    const auto x = bits(a);
    const auto y = bits(b);
    return a.id != b.id || a.grasp != b.grasp || std::memcmp(x.data(), y.data(), sizeof x) != 0;
}

std::set<int> named(const TickResult& r) {
    std::set<int> out;
    for (int i = 0; i < r.changed_count; ++i) {
        out.insert(r.changed_objects[static_cast<std::size_t>(i)]);
    }
    return out;
}

TEST(ChangedObjects, TheFirstStepNamesEveryObjectInOrder) {
    Model model;
    model.hands[0] = HandGeometry::defaults(true);
    State state = makeState(model, handd::testing::objectGrid(10, 10));
    TickResult result = makeResult(state);
    step(model, state, handd::testing::gridSweep(0), result);
    ASSERT_EQ(result.changed_count, 100);
    for (int i = 0; i < 100; ++i) {
        EXPECT_EQ(result.changed_objects[static_cast<std::size_t>(i)], i);
    }
}

// Through a sweep that pushes, grasps and leaves objects, in every mode: the named set is the
// set of objects that differ from the tick before, no more and no fewer, ascending.
TEST(ChangedObjects, EachStepNamesExactlyTheObjectsThatDiffer) {
    for (const Mode mode : {Mode::Contact, Mode::Grasp, Mode::Coupled}) {
        SCOPED_TRACE(static_cast<int>(mode));
        Model model;
        model.hands[0] = HandGeometry::defaults(true);
        model.params.mode = mode;
        State state = makeState(model, handd::testing::objectGrid(40, 25));
        TickResult result = makeResult(state);
        step(model, state, handd::testing::gridSweep(0), result);
        int named_total = 0;
        int stopped = 0; // named with zero increments: a move ended, or a grasp changed
        for (int tick = 1; tick < 2000; ++tick) {
            const std::vector<ObjectResult> before = result.objects;
            TickInput input = handd::testing::gridSweep(tick);
            if (tick % 500 >= 490) {
                // The hand leaves at once: what it pushed last tick is out of its reach now,
                // and still changes (its increments fall to zero).
                input.world_from_tracker.position += Vec3(5.0, 0.0, 0.0);
            }
            step(model, state, input, result);
            std::set<int> expected;
            for (std::size_t o = 0; o < before.size(); ++o) {
                if (differ(before[o], result.objects[o])) {
                    expected.insert(static_cast<int>(o));
                }
            }
            ASSERT_EQ(named(result), expected) << "tick " << tick;
            for (int i = 1; i < result.changed_count; ++i) {
                ASSERT_LT(result.changed_objects[static_cast<std::size_t>(i - 1)],
                          result.changed_objects[static_cast<std::size_t>(i)]);
            }
            named_total += result.changed_count;
            for (const int o : expected) {
                const ObjectResult& r = result.objects[static_cast<std::size_t>(o)];
                stopped += r.linear_increment == Vec3(0.0) && r.angular_increment == Vec3(0.0);
            }
        }
        EXPECT_GT(named_total, 100) << "objects moved";
        EXPECT_LT(named_total, 1999 * 1000 / 10) << "most of the scene stays put";
        EXPECT_GT(stopped, 0) << "a move that ends is a change too";
    }
}

} // namespace
} // namespace handd::model
