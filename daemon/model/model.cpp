// The contact model's step: automaton, object motion, corrected locations, grasp, posture.
#include "daemon/model/model.hpp"

#include "daemon/model/grasp.hpp"
#include "daemon/model/posture.hpp"

namespace handd::model {

State makeState(const Model& model, std::vector<Object> objects) {
    (void)model;
    State state;
    state.grasp.resize(objects.size());
    state.scratch.resize(objects.size());
    state.bounds.resize(objects.size());
    state.objects = std::move(objects);
    return state;
}

TickResult makeResult(const State& state) {
    TickResult result;
    result.objects.resize(state.objects.size());
    return result;
}

void resetContacts(State& state) {
    state.sensors.fill(SensorMemory{});
    for (GraspMemory& g : state.grasp) {
        g = GraspMemory{};
    }
}

namespace {

// A secure grasp carries its object with the wrist: the object and the memories of the
// sensors touching it take the wrist's rigid increment, so that the contact model then
// sees only the fingers' motion relative to the hand (the hand-frame reading of §7).
void carryGraspedObjects(State& state, const Pose& world_from_wrist) {
    const Pose increment = world_from_wrist * state.prev_world_from_wrist.inverse();
    for (std::size_t i = 0; i < state.objects.size(); ++i) {
        if (state.grasp[i].state != GraspState::SecureGrasp) {
            continue;
        }
        Pose& pose = state.objects[i].world_from_object;
        pose = increment * pose;
        pose.orientation = glm::normalize(pose.orientation);
        for (SensorMemory& m : state.sensors) {
            if (m.state != SensorState::Free && m.object == static_cast<int>(i)) {
                m.prev_measured = increment.apply(m.prev_measured);
                m.prev_corrected = increment.apply(m.prev_corrected);
                m.prev_normal = increment.rotate(m.prev_normal);
            }
        }
    }
}

// The corrected location of a sensor that stays in CORRECTION: along `normal` from p, out
// of the (possibly moved) object, then the object's normal there (§5, Fig. 7).
void correctAlongNormal(const Object& object, const Vec3& p, const Vec3& normal, double radius,
                        SensorMemory& memory) {
    const double t = rayExit(object, p, normal, radius);
    memory.prev_corrected = p + t * normal;
    memory.prev_normal = query(object, memory.prev_corrected).normal;
}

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

} // namespace

void step(const Model& model, State& state, const TickInput& input, TickResult& result) {
    const HandGeometry& hand = model.hand;
    const Params& params = model.params;
    const int sensor_count = hand.sensor_count;
    const std::span<const Object> objects(state.objects);

    // Measured posture.
    const Pose world_from_wrist = input.world_from_tracker * hand.tracker_from_wrist;
    result.measured_angles = clampToLimits(hand, input.measured);
    forwardKinematics(hand, world_from_wrist, result.measured_angles, result.measured_pose);

    for (std::size_t i = 0; i < state.objects.size(); ++i) {
        const Pose& pose = state.objects[i].world_from_object;
        state.scratch[i] = ObjectScratch{pose, pose, MotionSum{}, false, 0};
        state.bounds[i] = boundingRadius(state.objects[i].shape);
    }
    const std::span<const double> bounds(state.bounds);
    if (state.has_prev && params.mode != Mode::Contact) {
        carryGraspedObjects(state, world_from_wrist);
        for (std::size_t i = 0; i < state.objects.size(); ++i) {
            state.scratch[i].before_fingers = state.objects[i].world_from_object;
        }
    }

    // Each sensor decides its transition against the objects as they stand.
    std::array<SensorDecision, kMaxSensors> decisions{};
    for (int s = 0; s < sensor_count; ++s) {
        const std::size_t i = static_cast<std::size_t>(s);
        const Vec3& p = result.measured_pose.sensor_centre[i];
        decisions[i] =
            decideSensor(state.sensors[i], p, hand.sensors[i].radius, objects, params, bounds);
        if (decisions[i].emits && params.mode != Mode::Grasp) {
            const std::size_t o = static_cast<std::size_t>(decisions[i].object);
            state.scratch[o].sum.add(state.objects[o].world_from_object.position,
                                     decisions[i].application_point, decisions[i].displacement,
                                     params);
        }
    }

    // Objects move by the sum of what their sensors transmitted.
    for (std::size_t o = 0; o < state.objects.size(); ++o) {
        if (applyMotion(state.scratch[o].sum, params, state.objects[o].world_from_object)) {
            state.scratch[o].moved = true;
        }
    }

    // Corrected locations after the move become the next tick's reference.
    std::array<PostureTarget, kMaxSensors> targets{};
    for (int s = 0; s < sensor_count; ++s) {
        const std::size_t i = static_cast<std::size_t>(s);
        const SensorDecision& d = decisions[i];
        const Vec3& p = result.measured_pose.sensor_centre[i];
        const double r = hand.sensors[i].radius;
        SensorMemory& m = state.sensors[i];
        SensorResult& out = result.sensors[i];
        out = SensorResult{};
        out.transition = d.transition;
        out.measured_centre = p;
        out.profile = d.profile;
        if (d.emits) {
            out.displacement = d.displacement;
        }
        if (d.next == SensorState::Free) {
            m = SensorMemory{};
            out.corrected_centre = p;
            continue;
        }
        const std::size_t o = static_cast<std::size_t>(d.object);
        const Object& object = state.objects[o];
        const ObjectScratch& scratch = state.scratch[o];
        if (d.next == SensorState::Contact) {
            // The contact point is anchored in the object and moves with it.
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
                const Pose increment = object.world_from_object * scratch.before_fingers.inverse();
                anchor = increment.apply(anchor);
                normal = increment.rotate(normal);
            }
            m.prev_normal = normal;
            m.prev_corrected = anchor + r * normal;
        } else {
            const Vec3 along = d.transition == Transition::B ? d.first_normal : m.prev_normal;
            correctAlongNormal(object, p, along, r, m);
        }
        m.state = d.next;
        m.object = d.object;
        m.prev_measured = p;
        out.corrected_centre = m.prev_corrected;
        out.normal = m.prev_normal;
        targets[i] = PostureTarget{m.state, m.object, m.prev_corrected};
    }

    // Hand-level grasp automaton per object.
    Vec3 hand_centre;
    double hand_radius = 0.0;
    handSphere(hand, result.measured_pose, hand_centre, hand_radius);
    // Which fingers hold each object, from one pass over the finger sensors.
    for (int f = 0; f < kFingers; ++f) {
        for (int k = 0; k < kSensorsPerFinger; ++k) {
            const SensorMemory& m =
                state.sensors[static_cast<std::size_t>(fingerSensorIndex(f, k))];
            if (m.state != SensorState::Free) {
                state.scratch[static_cast<std::size_t>(m.object)].touching_fingers |=
                    static_cast<std::uint8_t>(1u << f);
            }
        }
    }
    for (std::size_t o = 0; o < state.objects.size(); ++o) {
        const Object& object = state.objects[o];
        const double reach = hand_radius + state.bounds[o];
        const Vec3 gap = hand_centre - object.world_from_object.position;
        GraspEvidence evidence;
        evidence.spheres_meet = glm::dot(gap, gap) < reach * reach;
        const std::uint8_t fingers = state.scratch[o].touching_fingers;
        const bool thumb = (fingers & (1u << kThumb)) != 0;
        const bool others = (fingers & ~(1u << kThumb)) != 0;
        evidence.thumb_and_finger = thumb && others;
        updateGrasp(state.grasp[o], evidence, input.time_s, params);
    }

    // Corrected posture for display.
    PostureOutcome outcome;
    correctPosture(
        hand, world_from_wrist, result.measured_angles, objects,
        std::span<const PostureTarget>(targets.data(), static_cast<std::size_t>(sensor_count)),
        params.tangency_tolerance, result.corrected_angles, outcome, bounds);
    forwardKinematics(hand, world_from_wrist, result.corrected_angles, result.corrected_pose);

    for (int s = 0; s < sensor_count; ++s) {
        const std::size_t i = static_cast<std::size_t>(s);
        SensorResult& out = result.sensors[i];
        const SensorMemory& m = state.sensors[i];
        out.state = m.state;
        out.object = m.object;
        out.object_id = m.object >= 0 ? state.objects[static_cast<std::size_t>(m.object)].id : -1;
        out.displayed_centre = result.corrected_pose.sensor_centre[i];
        out.residual_penetration =
            penetration(objects, out.displayed_centre, hand.sensors[i].radius, bounds);
    }

    for (std::size_t o = 0; o < state.objects.size(); ++o) {
        const Object& object = state.objects[o];
        const ObjectScratch& scratch = state.scratch[o];
        ObjectResult& out = result.objects[o];
        out.id = object.id;
        out.world_from_object = object.world_from_object;
        out.grasp = state.grasp[o].state;
        out.linear_increment = object.world_from_object.position - scratch.start.position;
        out.angular_increment = object.world_from_object == scratch.start
                                    ? Vec3(0.0)
                                    : vectorFromRotation(object.world_from_object.orientation *
                                                         glm::conjugate(scratch.start.orientation));
    }

    result.time_s = input.time_s;
    result.tick = state.ticks++;
    result.sensor_count = sensor_count;
    state.prev_world_from_wrist = world_from_wrist;
    state.has_prev = true;
}

} // namespace handd::model
