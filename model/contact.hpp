// The per-sensor virtual contact automaton of §3: states, transitions, contact profile.
#pragma once

#include "model/params.hpp"
#include <span>

#include "model/shape.hpp"

namespace handd::model {

enum class SensorState : std::uint8_t { Free, Correction, Contact };

// Letters of the paper's Fig. 8; None before the first tick.
enum class Transition : std::uint8_t { None, A, B, C, D, E, F, G, H };

char transitionLetter(Transition t);

// A sensor may touch several objects at once (a fingertip pressing two boxes side by side):
// it keeps one contact, with its own automaton and memory, per object it touches.
inline constexpr int kMaxContactsPerSensor = 3;

// Memory a sensor keeps for one object while not FREE with it (world frame).
struct SensorMemory {
    SensorState state = SensorState::Free;
    int object = -1;                 // index into the scene's objects
    Vec3 prev_measured{0.0};         // p̄
    Vec3 prev_corrected{0.0};        // c̄
    Vec3 prev_normal{0.0, 0.0, 1.0}; // n̄
};

// Contact profile of §3.2, against the previous tangent plane.
// What µ compares: the sensor's motion over µ's reference interval. For the paper's per-step
// µ it is p − p̄ and µ = |Ft| / Fc. Over an interval (the last tau of the path) the depth it
// is compared with is taken over the same interval: Fc, or the sensor's motion into the object
// over it when that is more (a finger pushing an object that gives way stays only as deep as
// its first penetration, one device sample of motion, while it has pushed that far).
struct MuReference {
    Vec3 motion{0.0};
    bool interval = false; // false: the step's motion, the paper's µ
};

// µ's numerator is the tangential part of the reference motion, its denominator fc_reference.
struct ContactProfile {
    double fc = 0.0; // h(p)
    double fn = 0.0; // n̄·(p̄ − p)
    Vec3 ft{0.0};    // (I − n̄n̄ᵀ)(p − p̄): what a holding contact transmits this tick
    double ft_norm = 0.0;
    double ft_reference_norm = 0.0; // |(I − n̄n̄ᵀ) reference motion|
    double fc_reference = 0.0;      // Fc, or max(Fc, −n̄·motion) over an interval
    double mu = 0.0;                // ft_reference_norm / fc_reference, +inf when <= epsilon
};

ContactProfile contactProfile(const SensorMemory& memory, const Vec3& p, double epsilon,
                              const MuReference& reference);
// The paper's per-step profile: the reference motion is p − p̄.
ContactProfile contactProfile(const SensorMemory& memory, const Vec3& p, double epsilon);

// One sensor's decision for this tick, before any object moves.
struct SensorDecision {
    Transition transition = Transition::None;
    SensorState next = SensorState::Free;
    int object = -1;
    ContactProfile profile;
    bool emits = false;          // C, E, F, G
    Vec3 displacement{0.0};      // d
    Vec3 application_point{0.0}; // q = c̄ − r n̄
    Vec3 first_normal{0.0};      // B: n(p) on the object before it moves
};

// B: the first penetration of object `index` by a sensor at p (no profile yet).
SensorDecision firstPenetration(const Object& object, int index, const Vec3& p);

// The transition of a contact that is not FREE (C, D, E, F, G, H) and what it emits, with
// µ from `reference` (see MuReference).
SensorDecision decideAttached(const SensorMemory& memory, const Vec3& p, double radius,
                              const Object& object, const Params& params,
                              const MuReference& reference);
// The same with `distance` = signedDistance(object, p), which the caller took.
SensorDecision decideAttached(const SensorMemory& memory, const Vec3& p, double radius,
                              const Object& object, const Params& params,
                              const MuReference& reference, double distance);

// One sensor, one contact, the paper's per-step µ: A or B for a FREE memory (the deepest
// colliding object), else decideAttached with p − p̄. `bounds`, when given, holds each
// object's boundingRadius() (see deepestPenetrated).
SensorDecision decideSensor(const SensorMemory& memory, const Vec3& p, double radius,
                            std::span<const Object> objects, const Params& params,
                            std::span<const double> bounds = {});

} // namespace handd::model
