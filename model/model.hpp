// The contact model's step: measured hand + scene in, corrected hand + contacts + objects out.
#pragma once

#include <span>
#include <vector>

#include "model/contact.hpp"
#include "model/hand.hpp"
#include "model/motion.hpp"
#include "model/object_grid.hpp"
#include "model/params.hpp"
#include "model/path.hpp"
#include "model/shape.hpp"

namespace handd::model {

enum class GraspState : std::uint8_t { FreeHand, Grasping, SecureGrasp };

// Hands one step drives against one scene (docs/model.md, "Two hands").
inline constexpr int kMaxHands = 2;

// Constant model data: never written by the step. hands[0, hand_count) each have their own
// geometry and side; the parameters are the scene's, shared by both.
struct Model {
    std::array<HandGeometry, kMaxHands> hands{};
    int hand_count = 1;
    Params params;
};

// Hand-level grasp memory for one object (§7).
struct GraspMemory {
    GraspState state = GraspState::FreeHand;
    double durable_since = -1.0; // s: start of thumb + finger contact, -1 when absent
    double lost_since = -1.0;    // s: start of its loss while SECURE_GRASP, -1 when held
};

// Per-object working space of one tick, kept in State so the step never allocates.
struct ObjectScratch {
    Pose start;          // pose at the start of the tick
    Pose before_fingers; // after a grasp carried it, before the fingers moved it
    MotionSum sum;       // displacements of this tick
    bool moved = false;  // by the fingers
    // Per hand, bit f: a sensor of that hand's finger f holds it, after the tick.
    std::array<std::uint8_t, kMaxHands> touching_fingers{};
    bool held = false; // a sensor has a contact with it at the start of the tick
};

// One sensor's contacts: the attached ones first, in the order they were made (the first is
// the primary, which the frame's sensor fields describe); the rest FREE.
using SensorContacts = std::array<SensorMemory, kMaxContactsPerSensor>;

struct TickResult;

// What the step keeps of one hand from tick to tick.
struct HandState {
    std::vector<GraspMemory> grasp; // this hand's automaton for each object
    std::array<SensorContacts, kMaxSensors> sensors{};
    // µ's reference motion (mu_over = tau): each sensor's measured path in world, and in the
    // wrist frame for the contacts a secure grasp carries (the hand-frame reading of §7);
    // with two hands, also in the other hand's wrist frame, for a contact with an object the
    // other hand carries (read in the holder's frame).
    SensorPaths world_paths;
    SensorPaths wrist_paths;
    SensorPaths other_wrist_paths;
    JointTurnCache measured_turns; // the measured posture's joint rotations
    Pose world_from_wrist;         // this tick's, set first in the step
    Pose other_wrist_from_world;   // with two hands: the other hand's, inverted, this tick
    Pose prev_world_from_wrist;
    bool has_prev = false;
};

// Everything the step mutates. Sized once by makeState(); the step never resizes it.
struct State {
    std::vector<Object> objects;
    std::array<HandState, kMaxHands> hands;
    int hand_count = 1;
    std::vector<ObjectScratch> scratch;
    std::vector<double> bounds; // boundingRadius() of each object (shapes never change)
    // An object the fingers moved this tick: world_from_object · before_fingers⁻¹, the rigid
    // increment every contact on it takes. Set by the move, read only while scratch.moved.
    std::vector<Pose> increment;
    // The broad phase's candidates of this tick (model/broad_phase.hpp): near[0, near_count),
    // sized for every object so that the step never grows it.
    std::vector<int> near;
    int near_count = 0;
    bool broad_phase = true; // false: every query visits every object (the tests' reference)
    // Scenes of kGridObjects and more: the objects' spatial hash, so that a tick visits the
    // objects near the hand, those it holds and those that changed, never the whole scene.
    ObjectGrid grid;
    std::vector<std::uint32_t> near_stamp;  // == near_mark: a candidate this tick
    std::vector<std::uint32_t> visit_stamp; // == visit_mark: in visit[] this tick
    std::uint32_t near_mark = 0;
    std::uint32_t visit_mark = 0;
    std::vector<int> visit; // the objects the grasp update and the report look at this tick
    int visit_count = 0;
    // The objects whose grasp memory, in some hand, may not be FREE_HAND:
    // grasping[0, grasping_count).
    std::vector<int> grasping;
    std::vector<std::uint8_t> in_grasping;
    int grasping_count = 0;
    bool near_stamped = false; // this tick's candidates came from the grid (near_stamp is set)
    const TickResult* reported_to = nullptr; // the result the last step reported into
    std::uint64_t ticks = 0;
    // The step's working space for each hand (model.cpp's StepScratch), made once by
    // makeState: every field a tick reads it writes first, so no tick pays to construct it.
    std::vector<std::byte> step_scratch;
};

// The hand whose secure grasp holds object o, -1 when none does (at most one hand does).
inline int holderOf(const State& state, std::size_t o) {
    for (int h = 0; h < state.hand_count; ++h) {
        if (state.hands[static_cast<std::size_t>(h)].grasp[o].state == GraspState::SecureGrasp) {
            return h;
        }
    }
    return -1;
}

// From this many objects on, the broad phase and the per-object bookkeeping use the grid;
// below, a loop over every object is as cheap and the small scenes keep it.
inline constexpr std::size_t kGridObjects = 256;

State makeState(const Model& model, std::vector<Object> objects);

// Measured state of one hand in one tick (a two-hand step takes one per hand, all with the
// same time).
struct TickInput {
    double time_s = 0.0; // tick time, monotonic
    Pose world_from_tracker;
    JointAngles measured{}; // calibrated, radians
};

// A contact of a sensor with one more object than its primary one.
struct ContactResult {
    SensorState state = SensorState::Free;
    Transition transition = Transition::None;
    int object = -1;
    int object_id = -1;
    Vec3 corrected_centre{0.0};
    Vec3 normal{0.0};
    ContactProfile profile;
    Vec3 displacement{0.0};
};

// A sensor: its primary contact in the fields below, further ones in `also`.
struct SensorResult {
    SensorState state = SensorState::Free;
    Transition transition = Transition::None;
    int object = -1;                   // scene index, -1 none
    int object_id = -1;                // the object's id, -1 none
    Vec3 measured_centre{0.0};         // p
    Vec3 corrected_centre{0.0};        // c̄' (exact, the next tick's reference); p when FREE
    Vec3 displayed_centre{0.0};        // from the corrected posture's kinematics
    Vec3 normal{0.0};                  // n̄' (zero when FREE)
    ContactProfile profile;            // zero when the sensor was FREE
    Vec3 displacement{0.0};            // d, zero when not emitted
    double residual_penetration = 0.0; // m, of the displayed centre, >= 0
    bool limit_reached = false;        // a joint limit stopped its posture correction
    std::array<ContactResult, kMaxContactsPerSensor - 1> also{};
    int also_count = 0;
};

struct ObjectResult {
    int id = 0;
    Pose world_from_object;
    Vec3 linear_increment{0.0};  // kt·v (+ carry)
    Vec3 angular_increment{0.0}; // Euler vector of this tick's rotation
    // The most advanced of the hands' grasp states on it, and the first hand in that state
    // (the holder when SECURE_GRASP); -1 when FREE_HAND.
    GraspState grasp = GraspState::FreeHand;
    int hand = -1;
};

// One hand's postures and sensors after a tick.
struct HandResult {
    JointAngles measured_angles{};
    JointAngles corrected_angles{};
    HandPose measured_pose;
    HandPose corrected_pose;
    int sensor_count = 0;
    std::array<SensorResult, kMaxSensors> sensors{};
};

struct TickResult {
    double time_s = 0.0;
    std::uint64_t tick = 0;
    std::array<HandResult, kMaxHands> hands{};
    int hand_count = 1;
    std::vector<ObjectResult> objects;
    // Scene indices, ascending, of the objects whose ObjectResult is not bit for bit the one
    // this result held before the step (every object on a result's first step):
    // changed_objects[0, changed_count). What a frame of object deltas carries.
    std::vector<int> changed_objects;
    int changed_count = 0;
    bool objects_reported = false; // a step has filled `objects` (makeResult: false)
};

// Sizes a result for a state; do it once, outside the loop.
TickResult makeResult(const State& state);

// One tick. Deterministic, allocation-free and lock-free once state and result are sized.
// inputs[h] is hand h's, for h in [0, model.hand_count).
void step(const Model& model, State& state, std::span<const TickInput> inputs, TickResult& result);

// One tick of a one-hand model.
inline void step(const Model& model, State& state, const TickInput& input, TickResult& result) {
    step(model, state, std::span<const TickInput>(&input, 1), result);
}

// Drops every contact and grasp memory (objects keep their poses).
void resetContacts(State& state);

} // namespace handd::model
