// The model step's benchmark cases, shared by bench_model (timing) and model_steps (callgrind).
#pragma once

#include <array>
#include <cstdint>
#include <utility>
#include <vector>

#include "model/model.hpp"

namespace handd::model::bench {

// The wrist sways +-0.1 mm along x, tick by tick, so that contacts keep working. With two
// hands the second, a left hand, stands `second_at` from the first and sways with it.
struct Bench {
    Model model;
    State state;
    TickResult result;
    std::array<std::array<TickInput, kMaxHands>, 2> inputs{}; // [sway][hand]
    std::uint64_t tick = 0;

    Bench(std::vector<Object> objects, const JointAngles& angles, int hands = 1,
          const Vec3& second_at = Vec3(0.0)) {
        model.hands[0] = HandGeometry::defaults();
        model.hands[1] = HandGeometry::defaults(false, Side::Left);
        model.hand_count = hands;
        model.params.mode = Mode::Contact;
        state = makeState(model, std::move(objects));
        result = makeResult(state);
        for (std::size_t i = 0; i < inputs.size(); ++i) {
            for (std::size_t h = 0; h < kMaxHands; ++h) {
                inputs[i][h].measured = angles;
                inputs[i][h].world_from_tracker.position =
                    Vec3(i == 0 ? 0.0 : 1e-4, 0.0, 0.0) + (h == 0 ? Vec3(0.0) : second_at);
            }
        }
    }
    void step() {
        auto& input = inputs[tick & 1];
        for (TickInput& hand : input) {
            hand.time_s = static_cast<double>(tick) * 1e-3;
        }
        model::step(
            model, state,
            std::span<const TickInput>(input.data(), static_cast<std::size_t>(model.hand_count)),
            result);
        ++tick;
    }
    int sensorsTouching() const {
        int touching = 0;
        for (int h = 0; h < result.hand_count; ++h) {
            const HandResult& hand = result.hands[static_cast<std::size_t>(h)];
            for (int i = 0; i < hand.sensor_count; ++i) {
                touching += hand.sensors[static_cast<std::size_t>(i)].state != SensorState::Free;
            }
        }
        return touching;
    }
};

inline Object box(int id, const Vec3& centre, const Vec3& half) {
    Object o;
    o.id = id;
    o.shape.kind = ShapeKind::Box;
    o.shape.half_extents = half;
    o.world_from_object.position = centre;
    return o;
}

// Two flat hands, a right one and a left one 0.6 m beside it, each inside a slab of its own
// as in contact15: 30 contacts, what a two-hand step costs beside contact15.
inline Bench contact15x2() {
    const Vec3 beside(0.6, 0.0, 0.0);
    Bench b({box(1, Vec3(0.0, 0.1, 0.014), Vec3(0.2, 0.2, 0.018)),
             box(2, beside + Vec3(0.0, 0.1, 0.014), Vec3(0.2, 0.2, 0.018))},
            JointAngles{}, 2, beside);
    b.model.params.kt = 0.0;
    b.model.params.kr = 0.0;
    for (int i = 0; i < 10; ++i) {
        b.step();
    }
    return b;
}

// Flat hand far from the only object: the automaton's A path and the kinematics.
inline Bench free15() {
    return Bench({box(1, Vec3(0.0, 0.0, 1.0), Vec3(0.05))}, JointAngles{});
}

// Flat hand inside a slab that all 15 sensors penetrate: every sensor in CONTACT, and the
// posture correction unfolding every finger.
inline Bench contact15() {
    Bench b({box(1, Vec3(0.0, 0.1, 0.014), Vec3(0.2, 0.2, 0.018))}, JointAngles{});
    // Fifteen contacts would carry the slab fifteen times the sway (v sums them): hold it
    // still so the state stays steady; every tick still does all the contact work.
    b.model.params.kt = 0.0;
    b.model.params.kr = 0.0;
    for (int i = 0; i < 10; ++i) {
        b.step();
    }
    return b;
}

// A cols x rows grid of small objects of all three shapes, 25 mm apart, from beside the hand
// outwards: the hand reaches some 100 of them (a few sensors touching), the rest lie far away.
inline Bench objectsGrid(int cols, int rows) {
    std::vector<Object> objects;
    for (int i = 0; i < cols; ++i) {
        for (int j = 0; j < rows; ++j) {
            Object o =
                box(rows * i + j, Vec3(-0.1 + 0.025 * i, 0.0 + 0.025 * j, 0.012), Vec3(0.006));
            o.shape.kind = static_cast<ShapeKind>((i + j) % 3);
            o.shape.radius = 0.006;
            o.shape.half_height = 0.006;
            objects.push_back(o);
        }
    }
    return Bench(std::move(objects), JointAngles{});
}

// 10 x 10: every object around the hand. 40 x 25 and 100 x 100: the same hand and contacts,
// most of the scene far away.
inline Bench objects100() {
    return objectsGrid(10, 10);
}
inline Bench objects1000() {
    return objectsGrid(40, 25);
}
inline Bench objects10000() {
    return objectsGrid(100, 100);
}

// contact15's slab, every sensor in CONTACT, in a scene of 10,000 objects: the slab and a
// 100 x 100 grid less one of small objects from 0.35 m beside the wrist outwards, beyond the
// hand's reach (what a large scene costs a hand busy with one object).
inline Bench contact15Scene10000() {
    std::vector<Object> objects{box(1, Vec3(0.0, 0.1, 0.014), Vec3(0.2, 0.2, 0.018))};
    for (int i = 0; i < 100; ++i) {
        for (int j = 0; j < 100 && objects.size() < 10000; ++j) {
            Object o =
                box(2 + 100 * i + j, Vec3(0.35 + 0.025 * i, -1.25 + 0.025 * j, 0.012), Vec3(0.006));
            o.shape.kind = static_cast<ShapeKind>((i + j) % 3);
            o.shape.radius = 0.006;
            o.shape.half_height = 0.006;
            objects.push_back(o);
        }
    }
    Bench b(std::move(objects), JointAngles{});
    b.model.params.kt = 0.0; // as contact15: the slab held still
    b.model.params.kr = 0.0;
    for (int i = 0; i < 10; ++i) {
        b.step();
    }
    return b;
}

} // namespace handd::model::bench
