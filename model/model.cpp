// The contact model's step: automaton, object motion, corrected locations, grasp, posture.
#include "model/model.hpp"

#include "model/broad_phase.hpp"
#include "model/grasp.hpp"
#include "model/object_pass.hpp"
#include "model/posture.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <new>
#include <type_traits>

namespace handd::model {

namespace {
void makeStepScratch(State& state);
} // namespace

State makeState(const Model& model, std::vector<Object> objects) {
    State state;
    makeStepScratch(state);
    state.hand_count = std::clamp(model.hand_count, 1, kMaxHands);
    for (HandState& hand : state.hands) {
        hand.grasp.resize(objects.size());
    }
    state.scratch.resize(objects.size());
    state.bounds.resize(objects.size());
    state.increment.resize(objects.size());
    state.near.resize(objects.size());
    state.near_stamp.assign(objects.size(), 0u);
    state.visit_stamp.assign(objects.size(), 0u);
    state.visit.resize(objects.size());
    state.grasping.resize(objects.size());
    state.in_grasping.assign(objects.size(), 0);
    state.objects = std::move(objects);
    for (std::size_t i = 0; i < state.objects.size(); ++i) {
        state.bounds[i] = boundingRadius(state.objects[i].shape);
    }
    if (state.objects.size() >= kGridObjects) {
        state.grid.build(state.objects, state.bounds);
    }
    return state;
}

TickResult makeResult(const State& state) {
    TickResult result;
    result.hand_count = state.hand_count;
    result.objects.resize(state.objects.size());
    result.changed_objects.resize(state.objects.size());
    return result;
}

// The grasping list keeps its entries: the next step visits them, reports their grasp's
// change and drops them.
void resetContacts(State& state) {
    for (HandState& hand : state.hands) {
        hand.sensors.fill(SensorContacts{});
        for (GraspMemory& g : hand.grasp) {
            g = GraspMemory{};
        }
    }
}

namespace {

// The corrected location of a sensor that stays in CORRECTION: along `normal` from p, out
// of the (possibly moved) object, then the object's normal there (§5, Fig. 7).
void correctAlongNormal(const Object& object, const Vec3& p, const Vec3& normal, double radius,
                        SensorMemory& memory) {
    const double t = rayExit(object, p, normal, radius);
    memory.prev_corrected = p + t * normal;
    memory.prev_normal = query(object, memory.prev_corrected).normal;
}

// A decision's storage, left unconstructed: zeroing all kMaxSensors × kMaxContactsPerSensor
// of them cost a free hand over a third of its step, yet a tick reads only the first
// decision_count[s] of sensor s, and decide() writes each of those first (set()).
union DecisionSlot {
    DecisionSlot() {} // constructs nothing: set() does, before any read
    SensorDecision d;
};
using SensorDecisions = std::array<DecisionSlot, kMaxContactsPerSensor>;
static_assert(std::is_trivially_copyable_v<SensorDecision> &&
              std::is_trivially_destructible_v<SensorDecision>);

// Starts the lifetime of slot j's decision (SensorDecision is trivially copyable and
// destructible, so this may overwrite a live one).
void set(SensorDecisions& decisions, int j, const SensorDecision& d) {
    std::construct_at(&decisions[static_cast<std::size_t>(j)].d, d);
}
const SensorDecision& get(const SensorDecisions& decisions, int j) {
    return decisions[static_cast<std::size_t>(j)].d;
}

// One hand's working space of one tick beside State: on the stack, so the step allocates
// nothing. decisions[s][j]: sensor s's contact j, its attached contacts first, then new ones
// (B); only j < decision_count[s] is ever set or read.
struct StepScratch {
    int hand = 0;  // its index in model.hands, state.hands, result.hands
    int hands = 1; // how many the step drives
    Pose world_from_wrist;
    std::array<SensorDecisions, kMaxSensors> decisions;
    std::array<int, kMaxSensors> decision_count{};
    std::array<int, kMaxSensors> attached_count{}; // decisions of contacts held before the tick
    std::array<PostureTarget, kMaxSensors> targets{};
    PostureOutcome posture;
    // Each sensor's penetrationIn() at its measured centre, as decide() found the objects:
    // the posture correction's, while no object has moved since (set for every sensor).
    std::array<double, kMaxSensors> measured_depth;
    // The measured posture's finger roots, as its kinematics took them: the posture pass's.
    FingerRoots measured_roots;
};
static_assert(std::is_trivially_destructible_v<StepScratch>);

static_assert(std::is_trivially_copyable_v<StepScratch>); // a copied State copies its bytes

void makeStepScratch(State& state) {
    state.step_scratch.resize(sizeof(StepScratch) * kMaxHands);
    static_assert(alignof(StepScratch) <= __STDCPP_DEFAULT_NEW_ALIGNMENT__);
    for (int h = 0; h < kMaxHands; ++h) {
        ::new (state.step_scratch.data() + sizeof(StepScratch) * static_cast<std::size_t>(h))
            StepScratch;
    }
}

// The hands' scratch in state.step_scratch, made there by makeState().
std::span<StepScratch> stepScratch(State& state, int hands) {
    return std::span<StepScratch>(
        std::launder(reinterpret_cast<StepScratch*>(state.step_scratch.data())),
        static_cast<std::size_t>(hands));
}

// Measure: each hand's measured posture, the broad phase, and each candidate's start pose
// (only candidates can move, so only their scratch is used); in `grasp` and `coupled` modes
// the objects held securely then travel with their holder's wrist.
void measure(const Model& model, State& state, std::span<const TickInput> inputs,
             TickResult& result, std::span<StepScratch> ticks) {
    const int hands = static_cast<int>(ticks.size());
    for (int h = 0; h < hands; ++h) {
        const auto i = static_cast<std::size_t>(h);
        const HandGeometry& hand = model.hands[i];
        HandResult& out = result.hands[i];
        HandState& hand_state = state.hands[i];
        StepScratch& tick = ticks[i];
        tick.hand = h;
        tick.hands = hands;
        tick.world_from_wrist = inputs[i].world_from_tracker * hand.tracker_from_wrist;
        hand_state.world_from_wrist = tick.world_from_wrist;
        out.measured_angles = clampToLimits(hand, inputs[i].measured);
        forwardKinematics(hand, tick.world_from_wrist, out.measured_angles, out.measured_pose,
                          hand_state.measured_turns, tick.measured_roots);
    }
    if (hands == 2) {
        state.hands[0].other_wrist_from_world = state.hands[1].world_from_wrist.inverse();
        state.hands[1].other_wrist_from_world = state.hands[0].world_from_wrist.inverse();
    }
    findNearObjects(model, state, hands, result);
    const SceneView near = nearScene(state);
    forEachObject(near, [&](std::size_t i) {
        const Pose& pose = state.objects[i].world_from_object;
        state.scratch[i] = ObjectScratch{pose, pose, MotionSum{}, false, {}, false};
    });
    if (model.params.mode == Mode::Contact) {
        return;
    }
    bool carried = false;
    for (int h = 0; h < hands; ++h) {
        if (state.hands[static_cast<std::size_t>(h)].has_prev) {
            carryGraspedObjects(state, h,
                                state.hands[static_cast<std::size_t>(h)].world_from_wrist);
            carried = true;
        }
    }
    if (carried) {
        forEachObject(near, [&](std::size_t i) {
            state.scratch[i].before_fingers = state.objects[i].world_from_object;
        });
    }
}

// µ's reference for one contact: the step's motion (p − p̄) in the paper's form; else the
// motion over the last tau of the path, in the holder's wrist frame when a secure grasp
// carries the object (the carry already moved p̄, c̄ and n̄ the same way).
MuReference muReference(const Model& model, const State& state, const StepScratch& tick, int sensor,
                        const SensorMemory& m, const Vec3& p, double now) {
    const Params& params = model.params;
    if (params.mu_over == MuOver::Step) {
        return MuReference{p - m.prev_measured, false};
    }
    const HandState& hand = state.hands[static_cast<std::size_t>(tick.hand)];
    const int holder =
        params.mode != Mode::Contact ? holderOf(state, static_cast<std::size_t>(m.object)) : -1;
    if (holder == tick.hand) {
        return MuReference{
            tick.world_from_wrist.rotate(hand.wrist_paths.motion(sensor, now, params.tau)), true};
    }
    if (holder >= 0) {
        return MuReference{state.hands[static_cast<std::size_t>(holder)].world_from_wrist.rotate(
                               hand.other_wrist_paths.motion(sensor, now, params.tau)),
                           true};
    }
    return MuReference{hand.world_paths.motion(sensor, now, params.tau), true};
}

// New contacts (B) of one sensor: the objects it now collides with and had no contact with at
// the start of the tick, deepest first, as many as it has room for. An object it just left
// (D, H) is among those it had, so a still-colliding sensor comes back through B next tick.
// On the way, the sensor's measured penetration (`measured_depth`): the deepest over the same
// objects and the same cull as penetrationIn(), the attached objects' distances taken from
// `attached_distance` (the automaton's, index by index with the sensor's memories).
void newContacts(const Model& model, const State& state, int s, const Vec3& p,
                 const std::array<double, kMaxContactsPerSensor>& attached_distance,
                 StepScratch& tick) {
    const auto hand = static_cast<std::size_t>(tick.hand);
    const SensorContacts& contacts = state.hands[hand].sensors[static_cast<std::size_t>(s)];
    const double r = model.hands[hand].sensors[static_cast<std::size_t>(s)].radius;
    auto& decisions = tick.decisions[static_cast<std::size_t>(s)];
    int& n = tick.decision_count[static_cast<std::size_t>(s)];
    const int attached = n;
    std::array<double, kMaxContactsPerSensor> depth{};
    double deepest = r; // as deepestPenetratedIn() takes it
    forEachObject(nearScene(state), [&](std::size_t o) {
        const Vec3 gap = p - state.objects[o].world_from_object.position;
        const double reach = state.bounds[o] + r;
        if (glm::dot(gap, gap) >= reach * reach) {
            return;
        }
        // An object it already has a contact with is decided by decideAttached(), whose
        // distance this is: no distance is taken twice a tick.
        int known = -1;
        for (int j = 0; j < kMaxContactsPerSensor; ++j) {
            const SensorMemory& m = contacts[static_cast<std::size_t>(j)];
            if (known < 0 && m.state != SensorState::Free && m.object == static_cast<int>(o)) {
                known = j;
            }
        }
        if (known >= 0) {
            const double phi = known < attached ? attached_distance[static_cast<std::size_t>(known)]
                                                : signedDistance(state.objects[o], p);
            deepest = phi < deepest ? phi : deepest;
            return;
        }
        const double phi = signedDistance(state.objects[o], p);
        deepest = phi < deepest ? phi : deepest;
        if (phi >= r) {
            return;
        }
        // Insertion into the new ones, deepest first; the shallowest falls off when full.
        int at = n;
        while (at > attached && depth[static_cast<std::size_t>(at - 1)] > phi) {
            --at;
        }
        if (at >= kMaxContactsPerSensor) {
            return;
        }
        for (int j = std::min(n, kMaxContactsPerSensor - 1); j > at; --j) {
            set(decisions, j, get(decisions, j - 1));
            depth[static_cast<std::size_t>(j)] = depth[static_cast<std::size_t>(j - 1)];
        }
        ::new (&decisions[static_cast<std::size_t>(at)].d)
            SensorDecision(firstPenetration(state.objects[o], static_cast<int>(o), p));
        depth[static_cast<std::size_t>(at)] = phi;
        n = std::min(n + 1, kMaxContactsPerSensor);
    });
    // penetrationIn(): 0 when nothing is within r.
    tick.measured_depth[static_cast<std::size_t>(s)] =
        deepest < r ? std::max(0.0, r - deepest) : 0.0;
}

// The decisions of the contacts the sensors have (decide()'s second and third loops), their
// distances taken: µ's references for every sensor, then the decisions.
void decideAttachedOnes(
    const Model& model, const State& state, const TickInput& input, const TickResult& result,
    StepScratch& tick,
    const std::array<std::array<double, kMaxContactsPerSensor>, kMaxSensors>& distances) {
    const auto h = static_cast<std::size_t>(tick.hand);
    const HandGeometry& geometry = model.hands[h];
    const HandState& hand = state.hands[h];
    // Left unconstructed, as the decisions are: only the first attached_count[s] are read.
    union ReferenceSlot {
        ReferenceSlot() {}
        MuReference reference;
    };
    std::array<std::array<ReferenceSlot, kMaxContactsPerSensor>, kMaxSensors> references;
    for (int s = 0; s < geometry.sensor_count; ++s) {
        const std::size_t i = static_cast<std::size_t>(s);
        const Vec3& p = result.hands[h].measured_pose.sensor_centre[i];
        for (int j = 0; j < tick.attached_count[i]; ++j) {
            ::new (&references[i][static_cast<std::size_t>(j)].reference) MuReference(
                muReference(model, state, tick, s, hand.sensors[i][static_cast<std::size_t>(j)], p,
                            input.time_s));
        }
    }
    for (int s = 0; s < geometry.sensor_count; ++s) {
        const std::size_t i = static_cast<std::size_t>(s);
        const Vec3& p = result.hands[h].measured_pose.sensor_centre[i];
        for (int j = 0; j < tick.attached_count[i]; ++j) {
            const SensorMemory& m = hand.sensors[i][static_cast<std::size_t>(j)];
            const Object& object = state.objects[static_cast<std::size_t>(m.object)];
            // Constructed in its slot: a copy of the returned decision would cost more than
            // the store-to-load forwarding it stalls on.
            ::new (&tick.decisions[i][static_cast<std::size_t>(j)].d) SensorDecision(
                decideAttached(m, p, geometry.sensors[i].radius, object, model.params,
                               references[i][static_cast<std::size_t>(j)].reference,
                               distances[i][static_cast<std::size_t>(j)]));
        }
    }
}

// Decide: every contact's transition against the objects as they stand, before any moves, so
// the result does not depend on sensor order; displacements are summed per object.
void decide(const Model& model, State& state, const TickInput& input, const TickResult& result,
            StepScratch& tick) {
    const auto h = static_cast<std::size_t>(tick.hand);
    const HandGeometry& geometry = model.hands[h];
    HandState& hand = state.hands[h];
    const Pose wrist_from_world = tick.world_from_wrist.inverse();
    const bool two = tick.hands == 2;
    // In loops over the sensors, each part for every sensor before the next (the paths and the
    // attached objects' distances, µ's references, the decisions, the new contacts and sums): a
    // sensor's work is independent of the others', and in short loops the processor overlaps
    // one sensor's chains of dependent operations (square roots, a division) with the next
    // one's. Only the sums depend on the order, and they keep the sensors'.
    std::array<std::array<double, kMaxContactsPerSensor>, kMaxSensors> distances;
    bool any = false;
    for (int s = 0; s < geometry.sensor_count; ++s) {
        const std::size_t i = static_cast<std::size_t>(s);
        const Vec3& p = result.hands[h].measured_pose.sensor_centre[i];
        hand.world_paths.record(s, input.time_s, p);
        hand.wrist_paths.record(s, input.time_s, wrist_from_world.apply(p));
        if (two) {
            hand.other_wrist_paths.record(s, input.time_s, hand.other_wrist_from_world.apply(p));
        }
        int n = 0;
        while (n < kMaxContactsPerSensor &&
               hand.sensors[i][static_cast<std::size_t>(n)].state != SensorState::Free) {
            ++n;
        }
        tick.decision_count[i] = tick.attached_count[i] = n;
        any = any || n > 0;
    }
    if (any) {
        // The attached objects' distances, each object's inverse pose taken once: the
        // sensors mostly touch one object, and none moves before the decisions.
        InverseMemo inverse;
        for (int s = 0; s < geometry.sensor_count; ++s) {
            const std::size_t i = static_cast<std::size_t>(s);
            const Vec3& p = result.hands[h].measured_pose.sensor_centre[i];
            for (int j = 0; j < tick.attached_count[i]; ++j) {
                const Object& object =
                    state.objects[static_cast<std::size_t>(hand.sensors[i][j].object)];
                distances[i][static_cast<std::size_t>(j)] =
                    signedDistance(object, inverse.of(object), p);
            }
        }
        decideAttachedOnes(model, state, input, result, tick, distances);
    }
    for (int s = 0; s < geometry.sensor_count; ++s) {
        const std::size_t i = static_cast<std::size_t>(s);
        const Vec3& p = result.hands[h].measured_pose.sensor_centre[i];
        const std::array<double, kMaxContactsPerSensor>& distance = distances[i];
        const int& n = tick.decision_count[i];
        newContacts(model, state, s, p, distance, tick);
        if (model.params.mode == Mode::Grasp) {
            continue;
        }
        for (int j = 0; j < n; ++j) {
            const SensorDecision& d = get(tick.decisions[i], j);
            if (d.emits) {
                const std::size_t o = static_cast<std::size_t>(d.object);
                state.scratch[o].sum.add(state.objects[o].world_from_object.position,
                                         d.application_point, d.displacement, model.params);
            }
        }
    }
}

// Move objects: each by the sum of what its sensors transmitted (only held objects, all
// among the broad phase's candidates, have any).
void moveObjects(const Model& model, State& state) {
    forEachObject(nearScene(state), [&](std::size_t o) {
        ObjectScratch& scratch = state.scratch[o];
        Pose& pose = state.objects[o].world_from_object;
        if (applyMotion(scratch.sum, model.params, pose)) {
            scratch.moved = true;
            state.increment[o] = pose * scratch.before_fingers.inverse();
        }
    });
}

// The corrected location of a sensor that holds (E, F): its contact point anchored in the
// object, moved with it. On E the anchor is first placed by the CORRECTION rule on the object
// as it stood before the fingers moved it.
void anchorContact(const Object& object, const ObjectScratch& scratch, const Pose& increment,
                   const SensorDecision& d, const Vec3& p, double r, SensorMemory& m) {
    Vec3 anchor = m.prev_corrected - r * m.prev_normal;
    Vec3 normal = m.prev_normal;
    if (d.transition == Transition::E) {
        const Object before{object.id, object.shape, scratch.before_fingers, object.mu_max};
        SensorMemory fresh = m;
        correctAlongNormal(before, p, m.prev_normal, r, fresh);
        normal = fresh.prev_normal;
        anchor = fresh.prev_corrected - r * normal;
    }
    if (scratch.moved) {
        anchor = increment.apply(anchor);
        normal = increment.rotate(normal);
    }
    m.prev_normal = normal;
    m.prev_corrected = anchor + r * normal;
}

// One contact's memory, in place, after its decision: its corrected location on the moved
// object (docs/contact-model.md §5), and p̄ = p.
void advanceMemory(const State& state, const SensorDecision& d, const Vec3& p, double r,
                   SensorMemory& m) {
    const std::size_t o = static_cast<std::size_t>(d.object);
    if (d.next == SensorState::Contact) {
        anchorContact(state.objects[o], state.scratch[o], state.increment[o], d, p, r, m);
    } else {
        const Vec3 along = d.transition == Transition::B ? d.first_normal : m.prev_normal;
        correctAlongNormal(state.objects[o], p, along, r, m);
    }
    m.state = d.next;
    m.object = d.object;
    m.prev_measured = p;
}

// `out = SensorResult{}`, field by field, the further contacts only as far as the last tick
// filled them (the rest are as constructed): the whole struct is 552 bytes, 15 or 20
// of them a tick, and a frame reads only also[0, also_count).
void resetResult(SensorResult& out) {
    static_assert(sizeof(SensorResult) == 552, "a new SensorResult field: reset it here");
    const int used = std::clamp(out.also_count, 0, static_cast<int>(out.also.size()));
    for (int j = 0; j < used; ++j) {
        out.also[static_cast<std::size_t>(j)] = ContactResult{};
    }
    out.state = SensorState::Free;
    out.transition = Transition::None;
    out.object = out.object_id = -1;
    out.measured_centre = out.corrected_centre = out.displayed_centre = out.normal = Vec3(0.0);
    out.profile = ContactProfile{};
    out.displacement = Vec3(0.0);
    out.residual_penetration = 0.0;
    out.limit_reached = false;
    out.also_count = 0;
}

// Correct locations: after the moves, every contact's corrected centre becomes the next
// tick's reference, and the sensor's contacts are rebuilt in order (released ones dropped).
// The primary contact (or, for a sensor now FREE, its first decision) fills the result.
void correctLocations(const Model& model, State& state, TickResult& result, StepScratch& tick) {
    const auto h = static_cast<std::size_t>(tick.hand);
    const HandGeometry& geometry = model.hands[h];
    HandResult& hand_out = result.hands[h];
    for (int s = 0; s < geometry.sensor_count; ++s) {
        const std::size_t i = static_cast<std::size_t>(s);
        const Vec3& p = hand_out.measured_pose.sensor_centre[i];
        const double r = geometry.sensors[i].radius;
        SensorResult& out = hand_out.sensors[i];
        PostureTarget& target = tick.targets[i];
        resetResult(out);
        out.measured_centre = out.corrected_centre = p;
        target.state = SensorState::Free;
        target.object = -1;
        target.corrected_centre = Vec3(0.0);
        target.also_count = 0; // also[] is read only below also_count
        const int n = tick.decision_count[i];
        if (n == 0) {
            out.transition = Transition::A;
        }
        // The memories are rebuilt in place, in order: the memory kept k-th comes from
        // decision j >= k, so each is read before anything is written over it.
        SensorContacts& memories = state.hands[h].sensors[i];
        const int attached = tick.attached_count[i];
        int kept = 0;
        for (int j = 0; j < n; ++j) {
            const SensorDecision& d = get(tick.decisions[i], j);
            if (j == 0) {
                out.transition = d.transition;
                out.profile = d.profile;
            }
            if (d.next == SensorState::Free) {
                continue;
            }
            // Attached decisions come first, in the order of the hand's sensors[i]; new ones start
            // from an empty memory.
            SensorMemory& m = memories[static_cast<std::size_t>(kept)];
            if (j >= attached) {
                m = SensorMemory{};
            } else if (kept != j) {
                m = memories[static_cast<std::size_t>(j)];
            }
            advanceMemory(state, d, p, r, m);
            if (kept == 0) {
                if (j != 0) { // decision 0's are there already
                    out.transition = d.transition;
                    out.profile = d.profile;
                }
                out.displacement = d.emits ? d.displacement : Vec3(0.0);
                out.corrected_centre = m.prev_corrected;
                out.normal = m.prev_normal;
                target.state = m.state;
                target.object = m.object;
                target.corrected_centre = m.prev_corrected;
            } else {
                ContactResult& c = out.also[static_cast<std::size_t>(out.also_count++)];
                c.state = m.state;
                c.transition = d.transition;
                c.object = m.object;
                c.object_id = state.objects[static_cast<std::size_t>(m.object)].id;
                c.corrected_centre = m.prev_corrected;
                c.normal = m.prev_normal;
                c.profile = d.profile;
                c.displacement = d.emits ? d.displacement : Vec3(0.0);
                target.also[static_cast<std::size_t>(target.also_count++)] = m.object;
            }
            ++kept;
        }
        if (n > 0 && kept == 0) {
            const SensorDecision& d = get(tick.decisions[i], 0);
            out.displacement = d.emits ? d.displacement : Vec3(0.0);
        }
        // Released ones: FREE again. Those past `attached` were FREE before the tick (a
        // sensor's memories are its contacts first, then FREE ones as constructed).
        for (int k = kept; k < attached; ++k) {
            memories[static_cast<std::size_t>(k)] = SensorMemory{};
        }
    }
}

bool sameVecBits(const Vec3& a, const Vec3& b) {
    static_assert(sizeof(Vec3) == 3 * sizeof(double));
    return std::memcmp(&a, &b, sizeof(Vec3)) == 0;
}

// Correct posture: the displayed hand, and each sensor's residual penetration in it.
// `still`: objectsWhereDecided().
void correctHandPosture(const Model& model, const State& state, TickResult& result,
                        StepScratch& tick, bool still) {
    const auto h = static_cast<std::size_t>(tick.hand);
    const HandGeometry& hand = model.hands[h];
    HandResult& hand_out = result.hands[h];
    const SceneView scene = nearScene(state);
    const auto sensor_count = static_cast<std::size_t>(hand.sensor_count);
    const std::span<const double> measured_depth =
        still ? std::span<const double>(tick.measured_depth.data(), sensor_count)
              : std::span<const double>();
    correctPostureFrom(hand, hand_out.measured_pose, hand_out.measured_angles, scene,
                       std::span<const PostureTarget>(tick.targets.data(), sensor_count),
                       model.params.tangency_tolerance, hand_out.corrected_angles,
                       hand_out.corrected_pose, tick.posture, &state.hands[h].measured_turns,
                       &tick.measured_roots, measured_depth);
    for (std::size_t i = 0; i < sensor_count; ++i) {
        SensorResult& out = hand_out.sensors[i];
        const SensorMemory& m = state.hands[h].sensors[i][0];
        out.limit_reached = tick.posture.limit_reached[i];
        out.state = m.state;
        out.object = m.object;
        out.object_id = m.object >= 0 ? state.objects[static_cast<std::size_t>(m.object)].id : -1;
        out.displayed_centre = hand_out.corrected_pose.sensor_centre[i];
        if (tick.posture.penetration_known[i]) {
            out.residual_penetration = tick.posture.penetration[i];
        } else if (still &&
                   sameVecBits(out.displayed_centre, hand_out.measured_pose.sensor_centre[i])) {
            out.residual_penetration = tick.measured_depth[i];
        } else {
            out.residual_penetration =
                penetrationIn(scene, out.displayed_centre, hand.sensors[i].radius);
        }
    }
}

} // namespace

// The phases in the order the paper's loop needs them; each reads what the previous wrote.
// Every hand decides against the objects as they stand before any moves, and the objects
// then move once by what both hands' contacts transmitted (docs/model.md, "Two hands").
namespace {

void stepHands(const Model& model, State& state, std::span<const TickInput> inputs,
               TickResult& result, int hands) {
    const std::span<StepScratch> ticks = stepScratch(state, hands);
    measure(model, state, inputs, result, ticks);
    for (StepScratch& tick : ticks) {
        decide(model, state, inputs[static_cast<std::size_t>(tick.hand)], result, tick);
    }
    moveObjects(model, state);
    for (StepScratch& tick : ticks) {
        correctLocations(model, state, result, tick);
    }
    updateGrasps(model, state, inputs[0].time_s, hands, result);
    const bool still = objectsWhereDecided(state);
    for (StepScratch& tick : ticks) {
        correctHandPosture(model, state, result, tick, still);
    }
    reportObjects(state, result);
    followObjects(state);

    result.time_s = inputs[0].time_s;
    result.tick = state.ticks++;
    for (const StepScratch& tick : ticks) {
        const auto h = static_cast<std::size_t>(tick.hand);
        result.hands[h].sensor_count = model.hands[h].sensor_count;
        state.hands[h].prev_world_from_wrist = tick.world_from_wrist;
        state.hands[h].has_prev = true;
    }
}

} // namespace

void step(const Model& model, State& state, std::span<const TickInput> inputs, TickResult& result) {
    const int hands = std::min({model.hand_count, state.hand_count, result.hand_count,
                                static_cast<int>(inputs.size()), kMaxHands});
    // A State made otherwise than by makeState() has no scratch: nothing to step.
    if (hands > 0 && state.step_scratch.size() >= sizeof(StepScratch) * kMaxHands) {
        stepHands(model, state, inputs, result, hands);
    }
}

} // namespace handd::model
