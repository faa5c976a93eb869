// The per-sensor virtual contact automaton of §3: states, transitions, contact profile.
#pragma once

#include "daemon/model/params.hpp"
#include <span>

#include "daemon/model/shape.hpp"

namespace handd::model {

enum class SensorState : std::uint8_t { Free, Correction, Contact };

// Letters of the paper's Fig. 8; None before the first tick.
enum class Transition : std::uint8_t { None, A, B, C, D, E, F, G, H };

char transitionLetter(Transition t);

// Memory a sensor keeps while not FREE (world frame).
struct SensorMemory {
    SensorState state = SensorState::Free;
    int object = -1;                 // index into the scene's objects
    Vec3 prev_measured{0.0};         // p̄
    Vec3 prev_corrected{0.0};        // c̄
    Vec3 prev_normal{0.0, 0.0, 1.0}; // n̄
};

// Contact profile of §3.2, against the previous tangent plane.
struct ContactProfile {
    double fc = 0.0; // h(p)
    double fn = 0.0; // n̄·(p̄ − p)
    Vec3 ft{0.0};    // (I − n̄n̄ᵀ)(p − p̄)
    double ft_norm = 0.0;
    double mu = 0.0; // |Ft| / Fc, +inf when Fc <= epsilon
};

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

// Decides the transition of one sensor with measured centre p and radius r.
// `bounds`, when given, holds each object's boundingRadius() (see deepestPenetrated).
SensorDecision decideSensor(const SensorMemory& memory, const Vec3& p, double radius,
                            std::span<const Object> objects, const Params& params,
                            std::span<const double> bounds = {});

} // namespace handd::model
