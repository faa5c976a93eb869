// The step's per-object passes: the grasp automata, the report of what changed, the grid's follow.
#include "model/object_pass.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>

#include "model/broad_phase.hpp"
#include "model/grasp.hpp"

namespace handd::model {

namespace {

// Hand bounding sphere over the measured sensors: centroid and farthest reach.
void handSphere(const HandGeometry& hand, const HandPose& pose, Vec3& centre, double& radius) {
    centre = Vec3(0.0);
    for (int s = 0; s < hand.sensor_count; ++s) {
        centre += pose.sensor_centre[static_cast<std::size_t>(s)];
    }
    centre /= static_cast<double>(hand.sensor_count);
    radius = 0.0;
    for (int s = 0; s < hand.sensor_count; ++s) {
        const std::size_t i = static_cast<std::size_t>(s);
        radius =
            std::max(radius, glm::length(pose.sensor_centre[i] - centre) + hand.sensors[i].radius);
    }
}

bool sameBits(double a, double b) {
    return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

bool sameBits(const Vec3& a, const Vec3& b) {
    return sameBits(a.x, b.x) && sameBits(a.y, b.y) && sameBits(a.z, b.z);
}

bool sameBits(const Pose& a, const Pose& b) {
    return sameBits(a.position, b.position) && sameBits(a.orientation.w, b.orientation.w) &&
           sameBits(a.orientation.x, b.orientation.x) &&
           sameBits(a.orientation.y, b.orientation.y) && sameBits(a.orientation.z, b.orientation.z);
}

// Bit for bit, so that -0.0 after 0.0 counts as a change: a client kept up to date by the
// changes holds exactly the daemon's values.
bool sameBits(const ObjectResult& a, const ObjectResult& b) {
    const Pose& p = a.world_from_object;
    const Pose& q = b.world_from_object;
    return a.id == b.id && a.grasp == b.grasp && a.hand == b.hand &&
           sameBits(p.position, q.position) && sameBits(p.orientation.w, q.orientation.w) &&
           sameBits(p.orientation.x, q.orientation.x) &&
           sameBits(p.orientation.y, q.orientation.y) &&
           sameBits(p.orientation.z, q.orientation.z) &&
           sameBits(a.linear_increment, b.linear_increment) &&
           sameBits(a.angular_increment, b.angular_increment);
}

// Object o's pose and this tick's increments, into the result when they changed.
void reportObject(const State& state, std::size_t o, bool candidate, bool all, TickResult& result) {
    const Object& object = state.objects[o];
    // An object that is no candidate did not move: it started the tick where it is.
    const Pose& start = candidate ? state.scratch[o].start : object.world_from_object;
    ObjectResult out;
    out.id = object.id;
    out.world_from_object = object.world_from_object;
    out.grasp = state.hands[0].grasp[o].state;
    out.hand = out.grasp == GraspState::FreeHand ? -1 : 0;
    if (state.hand_count == 2 && state.hands[1].grasp[o].state > out.grasp) {
        out.grasp = state.hands[1].grasp[o].state;
        out.hand = 1;
    }
    out.linear_increment = object.world_from_object.position - start.position;
    out.angular_increment = object.world_from_object == start
                                ? Vec3(0.0)
                                : vectorFromRotation(object.world_from_object.orientation *
                                                     glm::conjugate(start.orientation));
    if (all || !sameBits(out, result.objects[o])) {
        result.changed_objects[static_cast<std::size_t>(result.changed_count++)] =
            static_cast<int>(o);
        result.objects[o] = out;
    }
}

} // namespace

// Grasp: each hand's automaton per object, from the bounding spheres and which of its fingers
// hold it; the hand that holds an object securely is updated first, and another hand may not
// take it while it holds.
void updateGrasps(const Model& model, State& state, double time_s, int hands,
                  const TickResult& result) {
    std::array<Vec3, kMaxHands> hand_centre{};
    std::array<double, kMaxHands> hand_radius{};
    bool finite = true;
    for (int h = 0; h < hands; ++h) {
        const auto i = static_cast<std::size_t>(h);
        handSphere(model.hands[i], result.hands[i].measured_pose, hand_centre[i], hand_radius[i]);
        finite = finite && std::isfinite(hand_radius[i]) && std::isfinite(hand_centre[i].x) &&
                 std::isfinite(hand_centre[i].y) && std::isfinite(hand_centre[i].z);
        // Which fingers hold each object, from one pass over the finger sensors' contacts.
        for (int f = 0; f < kFingers; ++f) {
            for (int k = 0; k < kSensorsPerFinger; ++k) {
                for (const SensorMemory& m :
                     state.hands[i].sensors[static_cast<std::size_t>(fingerSensorIndex(f, k))]) {
                    if (m.state != SensorState::Free) {
                        state.scratch[static_cast<std::size_t>(m.object)].touching_fingers[i] |=
                            static_cast<std::uint8_t>(1u << f);
                    }
                }
            }
        }
    }
    const auto spheresMeet = [&](std::size_t h, std::size_t o) {
        const double reach = hand_radius[h] + state.bounds[o];
        const Vec3 gap = hand_centre[h] - state.objects[o].world_from_object.position;
        return glm::dot(gap, gap) < reach * reach;
    };
    const auto graspBy = [&](std::size_t h, std::size_t o, bool candidate, bool held_by_other) {
        GraspEvidence evidence;
        evidence.spheres_meet = spheresMeet(h, o);
        // Only a candidate can be touched; another's scratch is from an earlier tick.
        const std::uint8_t fingers = candidate ? state.scratch[o].touching_fingers[h] : 0;
        const bool thumb = (fingers & (1u << kThumb)) != 0;
        const bool others = (fingers & ~(1u << kThumb)) != 0;
        evidence.thumb_and_finger = thumb && others;
        evidence.held_by_other = held_by_other;
        GraspMemory& memory = state.hands[h].grasp[o];
        updateGrasp(memory, evidence, time_s, model.params);
        if (memory.state != GraspState::FreeHand && state.in_grasping[o] == 0) {
            state.in_grasping[o] = 1;
            state.grasping[static_cast<std::size_t>(state.grasping_count++)] = static_cast<int>(o);
        }
    };
    const auto grasp = [&](std::size_t o, bool candidate) {
        if (hands == 1) {
            graspBy(0, o, candidate, false);
            return;
        }
        const int holder = holderOf(state, o);
        if (holder >= 0) {
            graspBy(static_cast<std::size_t>(holder), o, candidate, false);
        }
        for (int h = 0; h < hands; ++h) {
            if (h != holder) {
                const int now = holderOf(state, o);
                graspBy(static_cast<std::size_t>(h), o, candidate, now >= 0 && now != h);
            }
        }
    };
    state.visit_count = -1; // every object
    if (state.near_stamped && finite) {
        // An object FREE_HAND whose sphere misses a hand's stays so for it (updateGrasp): only
        // the candidates, the objects grasped and those a hand's sphere meets need a look.
        MarkedList visit(state.visit, state.visit_stamp,
                         nextMark(state.visit_stamp, state.visit_mark));
        const auto add = [&](int o) { visit.add(o); };
        for (int i = 0; i < state.near_count; ++i) {
            add(state.near[static_cast<std::size_t>(i)]);
        }
        for (int i = 0; i < state.grasping_count; ++i) {
            add(state.grasping[static_cast<std::size_t>(i)]);
        }
        for (int h = 0; h < hands; ++h) {
            const auto i = static_cast<std::size_t>(h);
            state.grid.visit(hand_centre[i], hand_radius[i], [&](int o) {
                if (spheresMeet(i, static_cast<std::size_t>(o))) {
                    add(o);
                }
            });
        }
        for (int i = 0; i < visit.count(); ++i) {
            const auto o = static_cast<std::size_t>(state.visit[static_cast<std::size_t>(i)]);
            grasp(o, state.near_stamp[o] == state.near_mark);
        }
        state.visit_count = visit.count();
    } else {
        NearCursor near(state);
        for (std::size_t o = 0; o < state.objects.size(); ++o) {
            grasp(o, near.next(o));
        }
    }
    // Drop the entries back to FREE_HAND in every hand.
    int kept = 0;
    for (int i = 0; i < state.grasping_count; ++i) {
        const int o = state.grasping[static_cast<std::size_t>(i)];
        bool free = true;
        for (int h = 0; h < hands; ++h) {
            free =
                free &&
                state.hands[static_cast<std::size_t>(h)].grasp[static_cast<std::size_t>(o)].state ==
                    GraspState::FreeHand;
        }
        if (free) {
            state.in_grasping[static_cast<std::size_t>(o)] = 0;
        } else {
            state.grasping[static_cast<std::size_t>(kept++)] = o;
        }
    }
    state.grasping_count = kept;
}

// Each object's pose and this tick's increments, for the frame, and which of them changed.
// With the grid, only the objects visited by the grasp update and those that changed in the
// last report can have changed: an object that stayed out of reach kept its pose, its
// increments were zero already (else it changed then), and its grasp stayed FREE_HAND.
void reportObjects(State& state, TickResult& result) {
    const bool all = !result.objects_reported || state.reported_to != &result;
    if (!all && state.visit_count >= 0) {
        MarkedList visit(state.visit, state.visit_stamp, state.visit_mark, state.visit_count);
        for (int i = 0; i < result.changed_count; ++i) {
            visit.add(result.changed_objects[static_cast<std::size_t>(i)]);
        }
        const int count = visit.count();
        std::sort(state.visit.begin(), state.visit.begin() + count);
        result.changed_count = 0;
        for (int i = 0; i < count; ++i) {
            const auto o = static_cast<std::size_t>(state.visit[static_cast<std::size_t>(i)]);
            reportObject(state, o, state.near_stamp[o] == state.near_mark, false, result);
        }
    } else {
        result.changed_count = 0;
        NearCursor near(state);
        for (std::size_t o = 0; o < state.objects.size(); ++o) {
            reportObject(state, o, near.next(o), all, result);
        }
    }
    result.objects_reported = true;
    state.reported_to = &result;
}

// The grid follows the objects that may have moved: the candidates (every object without the
// broad phase, or when all were candidates).
void followObjects(State& state) {
    if (!state.grid.built()) {
        return;
    }
    if (state.near_stamped) {
        for (int i = 0; i < state.near_count; ++i) {
            const int o = state.near[static_cast<std::size_t>(i)];
            state.grid.update(
                o, state.objects[static_cast<std::size_t>(o)].world_from_object.position);
        }
        return;
    }
    for (std::size_t o = 0; o < state.objects.size(); ++o) {
        state.grid.update(static_cast<int>(o), state.objects[o].world_from_object.position);
    }
}

bool objectsWhereDecided(const State& state) {
    bool still = true;
    forEachObject(nearScene(state), [&](std::size_t o) {
        const ObjectScratch& scratch = state.scratch[o];
        still = still && (!scratch.moved ||
                          sameBits(state.objects[o].world_from_object, scratch.before_fingers));
    });
    return still;
}

// A secure grasp carries its object with the holder's wrist: the object and the memories of
// the sensors touching it, of either hand, take the wrist's rigid increment, so that the
// contact model then sees only the fingers' motion relative to the holding hand (the
// hand-frame reading of §7).
void carryGraspedObjects(State& state, int holder, const Pose& world_from_wrist) {
    const HandState& hand = state.hands[static_cast<std::size_t>(holder)];
    const Pose increment = world_from_wrist * hand.prev_world_from_wrist.inverse();
    forEachObject(nearScene(state), [&](std::size_t i) {
        if (hand.grasp[i].state != GraspState::SecureGrasp) {
            return;
        }
        Pose& pose = state.objects[i].world_from_object;
        pose = increment * pose;
        pose.orientation = glm::normalize(pose.orientation);
        for (int h = 0; h < state.hand_count; ++h) {
            for (SensorContacts& contacts : state.hands[static_cast<std::size_t>(h)].sensors) {
                for (SensorMemory& m : contacts) {
                    if (m.state != SensorState::Free && m.object == static_cast<int>(i)) {
                        m.prev_measured = increment.apply(m.prev_measured);
                        m.prev_corrected = increment.apply(m.prev_corrected);
                        m.prev_normal = increment.rotate(m.prev_normal);
                    }
                }
            }
        }
    });
}

} // namespace handd::model
