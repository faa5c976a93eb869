// Broad phase: a sphere about the wrist that no sensor can leave, tested once per object.
#include "model/broad_phase.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace handd::model {

namespace {

// Beyond rounding by orders of magnitude (positions are within 100 m, so their rounding is
// some 1e-14 m): an object is left out only when it is clearly out of reach.
constexpr double kSlack = 1e-3; // m

bool unitRotation(const Quat& q) {
    return std::abs(glm::dot(q, q) - 1.0) <= 1e-6;
}

// The grid's answer to the loop below: the same objects (those held, those in a secure grasp,
// those whose bounding sphere comes within either hand's reach), found among the cells near
// each wrist and sorted into index order.
void findInGrid(State& state, std::span<const Vec3> centres, std::span<const double> reaches) {
    MarkedList near(state.near, state.near_stamp, nextMark(state.near_stamp, state.near_mark));
    const auto add = [&](int o) { near.add(o); };
    for (int h = 0; h < state.hand_count; ++h) {
        for (const SensorContacts& contacts : state.hands[static_cast<std::size_t>(h)].sensors) {
            for (const SensorMemory& m : contacts) {
                if (m.state != SensorState::Free) {
                    add(m.object);
                }
            }
        }
    }
    for (int i = 0; i < state.grasping_count; ++i) {
        const int o = state.grasping[static_cast<std::size_t>(i)];
        if (holderOf(state, static_cast<std::size_t>(o)) >= 0) {
            add(o);
        }
    }
    for (std::size_t h = 0; h < centres.size(); ++h) {
        const Vec3 centre = centres[h];
        const double reach = reaches[h];
        state.grid.visit(centre, reach + kSlack, [&](int o) {
            const auto i = static_cast<std::size_t>(o);
            const Vec3 gap = state.objects[i].world_from_object.position - centre;
            const double bound = state.bounds[i];
            const double limit = reach + bound + kSlack;
            if (!(bound >= 0.0) || !(glm::dot(gap, gap) >= limit * limit)) {
                add(o);
            }
        });
    }
    std::sort(state.near.begin(), state.near.begin() + near.count());
    state.near_count = near.count();
    state.near_stamped = true;
}

} // namespace

std::uint32_t nextMark(std::vector<std::uint32_t>& stamps, std::uint32_t& mark) {
    if (++mark == 0) {
        std::fill(stamps.begin(), stamps.end(), 0u);
        mark = 1;
    }
    return mark;
}

double handReach(const HandGeometry& hand) {
    constexpr double kNone = std::numeric_limits<double>::infinity();
    // Each finger's distances from the wrist to its segments' ends, summed once (its base,
    // then each segment in turn: the sums a sensor's loop over its segments would take). The
    // step calls this every tick.
    std::array<std::array<double, kSegmentsPerFinger>, kFingers> end{};
    for (std::size_t f = 0; f < end.size(); ++f) {
        const FingerGeometry& g = hand.fingers[f];
        if (!unitRotation(g.wrist_from_base.orientation)) {
            return kNone;
        }
        double distance = glm::length(g.wrist_from_base.position);
        for (std::size_t k = 0; k < end[f].size(); ++k) {
            distance += std::abs(g.segment_length[k]);
            end[f][k] = distance;
        }
    }
    double reach = 0.0;
    for (int s = 0; s < hand.sensor_count; ++s) {
        const SensorSpec& spec = hand.sensors[static_cast<std::size_t>(s)];
        double distance = 0.0;
        if (spec.finger < 0) {
            distance = glm::length(spec.wrist_position);
        } else if (spec.finger < kFingers && spec.segment >= 0 &&
                   spec.segment < kSegmentsPerFinger) {
            distance =
                end[static_cast<std::size_t>(spec.finger)][static_cast<std::size_t>(spec.segment)];
        } else {
            return kNone;
        }
        // A negative radius only shrinks the narrow phase's culls; NaN anywhere: no culling.
        const double here = distance + std::max(spec.radius, 0.0);
        if (!std::isfinite(here)) {
            return kNone;
        }
        reach = std::max(reach, here);
    }
    return reach;
}

void findNearObjects(const Model& model, State& state, int hand_count, const TickResult& result) {
    if (!state.broad_phase) {
        return;
    }
    const auto hands = static_cast<std::size_t>(hand_count);
    std::array<Vec3, kMaxHands> centres;
    std::array<double, kMaxHands> reaches;
    bool finite = true;
    for (std::size_t h = 0; h < hands; ++h) {
        const HandGeometry& hand = model.hands[h];
        double reach = handReach(hand);
        const Pose& world_from_wrist = state.hands[h].world_from_wrist;
        if (!unitRotation(world_from_wrist.orientation)) {
            reach = std::numeric_limits<double>::infinity();
        }
        // x - x is 0 for a finite x and NaN otherwise: one test for every sensor's coordinates.
        double nonfinite = 0.0;
        for (int s = 0; s < hand.sensor_count; ++s) {
            const Vec3& p =
                result.hands[h].measured_pose.sensor_centre[static_cast<std::size_t>(s)];
            nonfinite += (p.x - p.x) + (p.y - p.y) + (p.z - p.z);
        }
        if (nonfinite != 0.0) {
            reach = std::numeric_limits<double>::infinity();
        }
        for (const SensorContacts& contacts : state.hands[h].sensors) {
            for (const SensorMemory& m : contacts) {
                if (m.state != SensorState::Free) {
                    state.scratch[static_cast<std::size_t>(m.object)].held = true;
                }
            }
        }
        const Vec3 centre = world_from_wrist.position;
        centres[h] = centre;
        reaches[h] = reach;
        finite = finite && std::isfinite(reach) && std::isfinite(centre.x) &&
                 std::isfinite(centre.y) && std::isfinite(centre.z);
    }
    state.near_stamped = false;
    if (state.grid.built() && finite) {
        findInGrid(state, std::span<const Vec3>(centres.data(), hands),
                   std::span<const double>(reaches.data(), hands));
        return;
    }
    int count = 0;
    if (hands == 1) { // the loop below for one hand, without its loops over hands
        const Vec3 centre = centres[0];
        const double reach = reaches[0];
        const std::vector<GraspMemory>& grasp = state.hands[0].grasp;
        for (std::size_t o = 0; o < state.objects.size(); ++o) {
            const Vec3 gap = state.objects[o].world_from_object.position - centre;
            const double bound = state.bounds[o];
            const double limit = reach + bound + kSlack;
            const bool carried = grasp[o].state == GraspState::SecureGrasp;
            if (state.scratch[o].held || carried || !(bound >= 0.0) ||
                !(glm::dot(gap, gap) >= limit * limit)) {
                state.near[static_cast<std::size_t>(count++)] = static_cast<int>(o);
            }
        }
        state.near_count = count;
        return;
    }
    for (std::size_t o = 0; o < state.objects.size(); ++o) {
        const double bound = state.bounds[o];
        // A secure grasp may carry its object before the sensors look at it (a candidate
        // whatever the mode, which is only more than needed).
        bool candidate = state.scratch[o].held || holderOf(state, o) >= 0 || !(bound >= 0.0);
        for (std::size_t h = 0; h < hands && !candidate; ++h) {
            const Vec3 gap = state.objects[o].world_from_object.position - centres[h];
            const double limit = reaches[h] + bound + kSlack;
            // The distance test is written as the narrow phase's culls are, so that NaN is kept.
            candidate = !(glm::dot(gap, gap) >= limit * limit);
        }
        if (candidate) {
            state.near[static_cast<std::size_t>(count++)] = static_cast<int>(o);
        }
    }
    state.near_count = count;
}

// When every object is a candidate (a small scene, or a large one all within reach) the
// queries take the plain loop: the same objects in the same order, one indirection less.
SceneView nearScene(const State& state) {
    return SceneView{
        state.objects, state.bounds,
        std::span<const int>(state.near.data(), static_cast<std::size_t>(state.near_count)),
        state.broad_phase && static_cast<std::size_t>(state.near_count) < state.objects.size()};
}

} // namespace handd::model
