// The per-sensor virtual contact automaton: transitions A–H and the contact profile (§3).
#include "model/contact.hpp"

#include <algorithm>
#include <limits>

namespace handd::model {

char transitionLetter(Transition t) {
    static constexpr char letters[] = "-ABCDEFGH";
    return letters[static_cast<int>(t)];
}

ContactProfile contactProfile(const SensorMemory& memory, const Vec3& p, double epsilon,
                              const MuReference& reference) {
    const Vec3& n = memory.prev_normal;
    ContactProfile profile;
    profile.fc = glm::dot(n, memory.prev_corrected - p);
    profile.fn = glm::dot(n, memory.prev_measured - p);
    const Vec3 moved = p - memory.prev_measured;
    profile.ft = moved - glm::dot(n, moved) * n;
    profile.ft_norm = glm::length(profile.ft);
    const Vec3& m = reference.motion;
    const double inward = -glm::dot(n, m);
    profile.ft_reference_norm = glm::length(m + inward * n);
    profile.fc_reference = reference.interval ? std::max(profile.fc, inward) : profile.fc;
    profile.mu = profile.fc_reference > epsilon ? profile.ft_reference_norm / profile.fc_reference
                                                : std::numeric_limits<double>::infinity();
    return profile;
}

ContactProfile contactProfile(const SensorMemory& memory, const Vec3& p, double epsilon) {
    return contactProfile(memory, p, epsilon, MuReference{p - memory.prev_measured, false});
}

SensorDecision firstPenetration(const Object& object, int index, const Vec3& p) {
    SensorDecision decision;
    decision.transition = Transition::B;
    decision.next = SensorState::Correction;
    decision.object = index;
    decision.first_normal = query(object, p).normal;
    return decision;
}

SensorDecision decideSensor(const SensorMemory& memory, const Vec3& p, double radius,
                            std::span<const Object> objects, const Params& params,
                            std::span<const double> bounds) {
    if (memory.state == SensorState::Free) {
        double distance = 0.0;
        const int hit = deepestPenetrated(objects, p, radius, distance, bounds);
        if (hit < 0) {
            SensorDecision decision;
            decision.transition = Transition::A;
            return decision;
        }
        return firstPenetration(objects[static_cast<std::size_t>(hit)], hit, p);
    }
    return decideAttached(memory, p, radius, objects[static_cast<std::size_t>(memory.object)],
                          params, MuReference{p - memory.prev_measured, false});
}

SensorDecision decideAttached(const SensorMemory& memory, const Vec3& p, double radius,
                              const Object& object, const Params& params,
                              const MuReference& reference) {
    return decideAttached(memory, p, radius, object, params, reference, signedDistance(object, p));
}

SensorDecision decideAttached(const SensorMemory& memory, const Vec3& p, double radius,
                              const Object& object, const Params& params,
                              const MuReference& reference, double distance) {
    SensorDecision decision;
    const bool colliding = distance < radius;
    const ContactProfile profile = contactProfile(memory, p, params.epsilon, reference);
    const bool holds = profile.mu < object.mu_max;
    decision.profile = profile;
    decision.object = memory.object;
    if (memory.state == SensorState::Correction) {
        if (!colliding) {
            decision.transition = Transition::D;
        } else if (holds) {
            decision.transition = Transition::E;
            decision.next = SensorState::Contact;
        } else {
            decision.transition = Transition::C;
            decision.next = SensorState::Correction;
        }
    } else {
        // CONTACT is tested against the previous half-space, not the primitive, so a thin
        // object turned between two fingers keeps its contacts. Withdrawal (h <= 0) always
        // releases, whatever the primitive says.
        if (profile.fc <= 0.0) {
            decision.transition = Transition::H;
        } else if (holds) {
            decision.transition = Transition::F;
            decision.next = SensorState::Contact;
        } else if (colliding) {
            decision.transition = Transition::G;
            decision.next = SensorState::Correction;
        } else {
            decision.transition = Transition::H;
        }
    }

    if (decision.next == SensorState::Free) {
        decision.object = -1;
        return decision;
    }
    // Only increasing penetration pushes (no gluing); the tangent part only while held.
    decision.emits = true;
    const Vec3& n = memory.prev_normal;
    decision.displacement = std::max(profile.fn, 0.0) * -n;
    if (decision.next == SensorState::Contact) {
        decision.displacement += profile.ft;
    }
    decision.application_point = memory.prev_corrected - radius * n;
    return decision;
}

} // namespace handd::model
