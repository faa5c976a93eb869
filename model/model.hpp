// The contact model's step: measured hand + scene in, corrected hand + contacts + objects out.
#pragma once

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

// Constant model data: never written by the step.
struct Model {
    HandGeometry hand;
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
    Pose start;                        // pose at the start of the tick
    Pose before_fingers;               // after a grasp carried it, before the fingers moved it
    MotionSum sum;                     // displacements of this tick
    bool moved = false;                // by the fingers
    std::uint8_t touching_fingers = 0; // bit f: a sensor of finger f holds it, after the tick
    bool held = false;                 // a sensor has a contact with it at the start of the tick
};

// One sensor's contacts: the attached ones first, in the order they were made (the first is
// the primary, which the frame's sensor fields describe); the rest FREE.
using SensorContacts = std::array<SensorMemory, kMaxContactsPerSensor>;

struct TickResult;

// Everything the step mutates. Sized once by makeState(); the step never resizes it.
struct State {
    std::vector<Object> objects;
    std::vector<GraspMemory> grasp;
    std::vector<ObjectScratch> scratch;
    std::vector<double> bounds; // boundingRadius() of each object (shapes never change)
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
    // The objects whose grasp memory may not be FREE_HAND: grasping[0, grasping_count).
    std::vector<int> grasping;
    std::vector<std::uint8_t> in_grasping;
    int grasping_count = 0;
    bool near_stamped = false; // this tick's candidates came from the grid (near_stamp is set)
    const TickResult* reported_to = nullptr; // the result the last step reported into
    std::array<SensorContacts, kMaxSensors> sensors{};
    // µ's reference motion (mu_over = tau): each sensor's measured path in world, and in the
    // wrist frame for the contacts a secure grasp carries (the hand-frame reading of §7).
    SensorPaths world_paths;
    SensorPaths wrist_paths;
    JointTurnCache measured_turns; // the measured posture's joint rotations
    Pose prev_world_from_wrist;
    bool has_prev = false;
    std::uint64_t ticks = 0;
};

// From this many objects on, the broad phase and the per-object bookkeeping use the grid;
// below, a loop over every object is as cheap and the small scenes keep it.
inline constexpr std::size_t kGridObjects = 256;

State makeState(const Model& model, std::vector<Object> objects);

// Measured hand state of one tick.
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
    GraspState grasp = GraspState::FreeHand;
};

struct TickResult {
    double time_s = 0.0;
    std::uint64_t tick = 0;
    JointAngles measured_angles{};
    JointAngles corrected_angles{};
    HandPose measured_pose;
    HandPose corrected_pose;
    int sensor_count = 0;
    std::array<SensorResult, kMaxSensors> sensors{};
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
void step(const Model& model, State& state, const TickInput& input, TickResult& result);

// Drops every contact and grasp memory (objects keep their poses).
void resetContacts(State& state);

} // namespace handd::model
