// Joint-space posture correction (§5 of the paper, docs/contact-model.md §6), base to tip.
#include "model/posture.hpp"

#include "model/joint_search.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <optional>

namespace handd::model {

namespace {

using joint_search::canTurn;
using joint_search::Frames;
using joint_search::JointSearch;
using joint_search::ObjectSet;
using joint_search::tangentAngle;

const PostureTarget kFreeTarget{}; // a sensor beyond `targets`

// What a pass over the fingers keeps: the half turns of the joints as it last set them, so
// that each chain takes a sin and cos only for the joints it turned (the same values, bit for
// bit), starting from the measured posture's; and the frames openLaterally() tries.
struct PassScratch {
    explicit PassScratch(const JointTurnCache* measured)
        : turns(measured != nullptr ? *measured : JointTurnCache{}) {}
    JointTurnCache turns;
    Frames trial;
};

// After joint kFlex0 + k of `finger` changed: the frames from segment k on (all of them for
// k = 0, whose joint follows the abduction).
void refreshFrames(const HandGeometry& hand, const Pose& world_from_wrist,
                   const JointAngles& angles, int finger, int k, Frames& frames,
                   JointTurnCache& turns) {
    if (k == 0) {
        fingerKinematics(hand, world_from_wrist, angles, finger, frames, turns);
    } else {
        fingerKinematicsAfter(hand, angles, finger, k, frames, turns);
    }
}

bool sameCentreBits(const Vec3& a, const Vec3& b) {
    return std::bit_cast<std::uint64_t>(a.x) == std::bit_cast<std::uint64_t>(b.x) &&
           std::bit_cast<std::uint64_t>(a.y) == std::bit_cast<std::uint64_t>(b.y) &&
           std::bit_cast<std::uint64_t>(a.z) == std::bit_cast<std::uint64_t>(b.z);
}

// A finger sensor's penetration at `centre`: the automaton's, taken at the measured centre,
// when `centre` is that centre bit for bit (the measured finger, a finger the pass left alone)
// and the caller has it; else taken here.
struct Depths {
    const HandPose& measured_pose;
    std::span<const double> measured; // per sensor, or empty

    double operator()(const SceneView& scene, const HandGeometry& hand, int finger, int k,
                      const Vec3& centre) const {
        const auto s = static_cast<std::size_t>(fingerSensorIndex(finger, k));
        if (s < measured.size() && sameCentreBits(centre, measured_pose.sensor_centre[s])) {
            return measured[s];
        }
        return penetrationIn(scene, centre, hand.sensors[s].radius);
    }
};

// Largest penetration of the finger's sensors [first, last) into any object.
double proximalPenetration(const SceneView& scene, const HandGeometry& hand, const Frames& frames,
                           int finger, int first, int last, const Depths& depths) {
    double worst = 0.0;
    for (int k = first; k < last; ++k) {
        worst = std::max(worst, depths(scene, hand, finger, k, frames[k + 1].position));
    }
    return worst;
}

// Lateral opening (Fig. 10): realise the desired correction's component along the direction
// the abduction joint moves the sensor. Kept only when it reduces this sensor's penetration
// without pushing any proximal sensor of the finger deeper (abduction moves them all).
void openLaterally(const HandGeometry& hand, const Pose& world_from_wrist, const SceneView& scene,
                   const ObjectSet& object, const Vec3& desired, int finger, int k, double radius,
                   JointAngles& angles, Frames& frames, Frames& trial, JointTurnCache& turns,
                   const Depths& depths) {
    const FingerGeometry& g = hand.fingers[finger];
    const Pose world_from_base = world_from_wrist * g.wrist_from_base;
    const Vec3 axis = world_from_base.rotate(Vec3{0.0, 0.0, 1.0});
    const Vec3 centre = frames[k + 1].position;
    const Vec3 arm = centre - world_from_base.position;
    const Vec3 radial = arm - glm::dot(arm, axis) * axis;
    const double distance = glm::length(radial);
    if (distance < 1e-9) {
        return;
    }
    const Vec3 lateral_dir = glm::cross(axis, radial) / distance;
    const double lateral = glm::dot(desired - centre, lateral_dir);
    const int joint = jointIndex(finger, kAbduction);
    const JointLimit& lim = g.limits[kAbduction];
    const double old_angle = angles[joint];
    // A left hand's abduction turns the other way about its base z (hand.hpp).
    const double turn = abductionSense(hand.side) * std::atan2(lateral, distance);
    const double new_angle = std::clamp(old_angle + turn, lim.lower, lim.upper);
    if (new_angle == old_angle) {
        return;
    }
    const double before_self = radius - object.distance(centre);
    const double before_prox = proximalPenetration(scene, hand, frames, finger, 0, k, depths);
    angles[joint] = new_angle;
    fingerKinematics(hand, world_from_wrist, angles, finger, trial, turns);
    const double after_self = radius - object.distance(trial[k + 1].position);
    const double after_prox = proximalPenetration(scene, hand, trial, finger, 0, k, depths);
    if (after_self < before_self && after_prox <= before_prox) {
        frames = trial;
    } else {
        angles[joint] = old_angle;
    }
}

// The objects a sensor at `centre` is corrected out of (see ObjectSet); empty when none.
ObjectSet objectsToClear(const SceneView& scene, const PostureTarget& target, const Vec3& centre,
                         double r, bool attached) {
    ObjectSet set;
    if (attached) {
        set.add(scene.objects[static_cast<std::size_t>(target.object)]);
        for (int i = 0; i < target.also_count; ++i) {
            const int o = target.also[static_cast<std::size_t>(i)];
            if (o >= 0 && o < static_cast<int>(scene.objects.size())) {
                set.add(scene.objects[static_cast<std::size_t>(o)]);
            }
        }
        return set;
    }
    double phi = 0.0;
    const int deepest = deepestPenetratedIn(scene, centre, r, phi);
    if (deepest < 0) {
        return set;
    }
    set.add(scene.objects[static_cast<std::size_t>(deepest)]);
    forEachObject(scene, [&](std::size_t o) {
        if (static_cast<int>(o) == deepest) {
            return;
        }
        if (!scene.bounds.empty()) {
            const Vec3 gap = centre - scene.objects[o].world_from_object.position;
            const double reach = scene.bounds[o] + r;
            if (glm::dot(gap, gap) >= reach * reach) {
                return; // the bounding sphere is out of reach: no signed distance needed
            }
        }
        if (signedDistance(scene.objects[o], centre) < r) {
            set.add(scene.objects[o]);
        }
    });
    return set;
}

// Corrects one sensor of one finger (one iteration of the paper's inner loop).
void correctSensor(const HandGeometry& hand, const Pose& world_from_wrist, const SceneView& scene,
                   const PostureTarget& target, int finger, int k, double tolerance,
                   JointAngles& angles, Frames& frames, Frames& trial, JointTurnCache& turns,
                   const Depths& depths, PostureOutcome& outcome) {
    const int sensor = fingerSensorIndex(finger, k);
    const double r = hand.sensors[sensor].radius;
    const Vec3 centre = frames[k + 1].position;
    const bool attached = target.state != SensorState::Free && target.object >= 0 &&
                          target.object < static_cast<int>(scene.objects.size());
    const ObjectSet set = objectsToClear(scene, target, centre, r, attached);
    if (set.count == 0) {
        return; // a FREE sensor touching nothing
    }
    double phi = set.distance(centre);
    const int joint = jointIndex(finger, kFlex0 + k);
    const JointLimit& lim = hand.fingers[finger].limits[kFlex0 + k];
    bool found = false;

    if (phi < r) {
        if (hand.fingers[finger].lateral_opening) {
            // A FREE sensor has no exact correction: push it out along the local normal of
            // the deepest object. An attached one realises its primary contact's.
            Vec3 desired = target.corrected_centre;
            if (!attached) {
                const SurfaceQuery q = query(*set.objects[0], centre);
                desired = q.closest + r * q.normal;
            }
            openLaterally(hand, world_from_wrist, scene, set, desired, finger, k, r, angles, frames,
                          trial, turns, depths);
            phi = set.distance(frames[k + 1].position);
        }
        if (phi < r) {
            // A joint at its limit cannot unfold (no search to build), and a search that
            // leaves its angle as it was leaves the frames as they are.
            const double start = angles[joint];
            if (canTurn(start, lim.lower, true)) {
                const JointSearch search(set, r, frames, k, k, start);
                angles[joint] =
                    tangentAngle(search, angles, joint, lim.lower, true, tolerance, phi - r, found);
            }
            outcome.limit_reached[sensor] = !found;
            if (std::bit_cast<std::uint64_t>(angles[joint]) !=
                std::bit_cast<std::uint64_t>(start)) {
                refreshFrames(hand, world_from_wrist, angles, finger, k, frames, turns);
            }
        }
    } else if (attached && canTurn(angles[joint], lim.upper, false)) {
        // Fold onto the surface; with no tangency before the upper limit the joint stays put,
        // so folding never swings a finger at an object it cannot reach.
        const JointSearch search(set, r, frames, k, k, angles[joint]);
        const double folded =
            tangentAngle(search, angles, joint, lim.upper, false, tolerance, phi - r, found);
        if (found) {
            angles[joint] = folded;
            refreshFrames(hand, world_from_wrist, angles, finger, k, frames, turns);
        }
    }
}

} // namespace

void correctPosture(const HandGeometry& hand, const Pose& world_from_wrist,
                    const JointAngles& measured, std::span<const Object> objects,
                    std::span<const PostureTarget> targets, double tolerance,
                    JointAngles& corrected, PostureOutcome& outcome,
                    std::span<const double> bounds) {
    correctPostureIn(hand, world_from_wrist, measured, SceneView{objects, bounds, {}, false},
                     targets, tolerance, corrected, outcome);
}

void correctPostureIn(const HandGeometry& hand, const Pose& world_from_wrist,
                      const JointAngles& measured, const SceneView& scene,
                      std::span<const PostureTarget> targets, double tolerance,
                      JointAngles& corrected, PostureOutcome& outcome) {
    HandPose measured_pose;
    forwardKinematics(hand, world_from_wrist, measured, measured_pose);
    HandPose corrected_pose;
    correctPostureFrom(hand, measured_pose, measured, scene, targets, tolerance, corrected,
                       corrected_pose, outcome);
}

void correctPostureFrom(const HandGeometry& hand, const HandPose& measured_pose,
                        const JointAngles& measured, const SceneView& scene,
                        std::span<const PostureTarget> targets, double tolerance,
                        JointAngles& corrected, HandPose& corrected_pose, PostureOutcome& outcome,
                        const JointTurnCache* measured_turns,
                        std::span<const double> measured_depth) {
    const Pose& world_from_wrist = measured_pose.world_from_wrist;
    corrected = measured;
    corrected_pose = measured_pose; // the fingers the pass leaves alone, and the palm
    outcome = PostureOutcome{};
    const double tol = std::max(tolerance, 1e-9);
    const Depths depths{measured_pose, measured_depth};
    // Made for the first finger the pass corrects (a free hand's step makes none).
    std::optional<PassScratch> pass;
    for (int f = 0; f < kFingers; ++f) {
        // The non-FREE sensor closest to the base starts this finger's pass.
        int first = -1;
        for (int k = 0; k < kSensorsPerFinger && first < 0; ++k) {
            const int s = fingerSensorIndex(f, k);
            if (s < static_cast<int>(targets.size()) && targets[s].state != SensorState::Free) {
                first = k;
            }
        }
        if (first < 0) {
            continue;
        }
        if (!pass) {
            pass.emplace(measured_turns);
        }
        JointTurnCache& turns = pass->turns;
        Frames& trial = pass->trial;
        Frames frames = measured_pose.bone[f];
        const double measured_worst =
            proximalPenetration(scene, hand, frames, f, 0, kSensorsPerFinger, depths);
        // stage[m]: the finger's joints after m sensors of the pass (stage[0]: measured).
        std::array<std::array<double, kJointsPerFinger>, kSensorsPerFinger + 1> stage{};
        const auto save = [&](int m) {
            for (int j = 0; j < kJointsPerFinger; ++j) {
                stage[m][j] = corrected[jointIndex(f, j)];
            }
        };
        save(0);
        int stages = 1;
        for (int k = first; k < kSensorsPerFinger; ++k) {
            const int s = fingerSensorIndex(f, k);
            const PostureTarget& target =
                s < static_cast<int>(targets.size()) ? targets[s] : kFreeTarget;
            correctSensor(hand, world_from_wrist, scene, target, f, k, tol, corrected, frames,
                          trial, turns, depths, outcome);
            save(stages++);
        }
        // A proximal fix can push a distal sensor deeper than anything measured, and that
        // sensor's own joint may be unable to free it: keep the latest stage of the pass that
        // penetrates no more than the measured finger, and flag the sensors it leaves colliding.
        // The pass leaves `frames` at its last stage, so that one needs no kinematics.
        for (int m = stages - 1; m >= 0; --m) {
            if (m < stages - 1) {
                for (int j = 0; j < kJointsPerFinger; ++j) {
                    corrected[jointIndex(f, j)] = stage[m][j];
                }
                fingerKinematics(hand, world_from_wrist, corrected, f, frames, turns);
            }
            std::array<double, kSensorsPerFinger> depth{};
            double worst = 0.0; // as proximalPenetration() takes it
            for (int k = 0; k < kSensorsPerFinger; ++k) {
                depth[k] = depths(scene, hand, f, k, frames[k + 1].position);
                worst = std::max(worst, depth[k]);
            }
            if (m == 0 || worst <= measured_worst) {
                for (int k = 0; k < kSensorsPerFinger; ++k) {
                    const int s = fingerSensorIndex(f, k);
                    if (k >= first + m && depth[k] > 0.0) {
                        outcome.limit_reached[s] = true;
                    }
                    // The displayed centre's depth, when sensor s is this one's.
                    const SensorSpec& spec = hand.sensors[s];
                    if (spec.finger == f && spec.segment == k) {
                        outcome.penetration[s] = depth[k];
                        outcome.penetration_known[s] = true;
                    }
                }
                break;
            }
        }
        corrected_pose.bone[f] = frames;
    }
    for (int s = 0; s < hand.sensor_count; ++s) {
        const SensorSpec& spec = hand.sensors[s];
        if (spec.finger >= 0) {
            corrected_pose.sensor_centre[s] =
                corrected_pose.bone[spec.finger][spec.segment + 1].position;
        }
    }
}

double penetration(std::span<const Object> objects, const Vec3& centre, double radius,
                   std::span<const double> bounds) {
    return penetrationIn(SceneView{objects, bounds, {}, false}, centre, radius);
}

double penetrationIn(const SceneView& scene, const Vec3& centre, double radius) {
    double phi = 0.0;
    const int o = deepestPenetratedIn(scene, centre, radius, phi);
    return o < 0 ? 0.0 : std::max(0.0, radius - phi);
}

} // namespace handd::model
