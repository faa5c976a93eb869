// Joint-space posture correction (§5 of the paper, docs/contact-model.md §6), base to tip.
#include "model/posture.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <optional>

namespace handd::model {

namespace {

using Frames = std::array<Pose, kSegmentsPerFinger + 1>;

constexpr double kStep = 0.025;    // rad: bracketing step of the root finds (~1 mm at 5 cm)
constexpr int kMaxBisections = 60; // refinement steps, a bound never met in practice
// A sweep covers at most one full turn (past it the sensor only retraces its circle), in at
// most kMaxSweepSteps steps: a bound on the loop whatever the limits (even +-1e300 or NaN).
constexpr double kFullTurn = 6.283185307179586;
constexpr int kMaxSweepSteps = static_cast<int>(kFullTurn / kStep) + 2;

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

// The objects one sensor is corrected out of: the ones it is attached to, or for a FREE
// sensor the ones it penetrates. Its clearance is the smallest over them, so unfolding stops
// only once it is clear of every one, and folding stops at the first it meets.
// Each object's inverse pose is taken once: a root find queries the same few objects a
// dozen times (signedDistance() computes the same inverse, so the distances are the same).
// Only the first `count` entries are ever set or read, so the rest are left unconstructed
// (15 sets a tick, each zeroing 200 bytes, were some 500 instructions a contact15 step).
struct ObjectSet {
    union Inverse {
        Inverse() {} // constructs nothing: add() does
        Pose pose;
    };
    std::array<const Object*, kMaxContactsPerSensor> objects;
    std::array<Inverse, kMaxContactsPerSensor> inverse;
    int count = 0;

    void add(const Object& o) {
        if (count < kMaxContactsPerSensor) {
            ::new (&inverse[static_cast<std::size_t>(count)].pose)
                Pose(o.world_from_object.inverse());
            objects[static_cast<std::size_t>(count++)] = &o;
        }
    }
    const Pose& objectFromWorld(int i) const { return inverse[static_cast<std::size_t>(i)].pose; }
    double distanceTo(int i, const Vec3& x) const {
        return signedDistanceLocal(objects[static_cast<std::size_t>(i)]->shape,
                                   objectFromWorld(i).apply(x));
    }
    double distance(const Vec3& x) const {
        double d = distanceTo(0, x);
        for (int i = 1; i < count; ++i) {
            d = std::min(d, distanceTo(i, x));
        }
        return d;
    }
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

// Everything a root find on one flexion joint of one finger needs. Turning that joint
// moves the sensor on a circle fixed by the frames of the moment: in each object's frame the
// sensor is at centre + cos(t) u + sin(t) w for a turn t, so an evaluation is a sin and cos,
// two multiply-adds and a distance, instead of the finger's chain or two rotations.
struct JointSearch {
    struct Circle {
        Vec3 centre; // the sensor's circle, in one object's frame
        Vec3 u;
        Vec3 w;
    };
    const ObjectSet& objects;
    double radius;
    double theta0 = 0.0;
    double arm = 0.0;                                  // the sensor's distance from the joint axis
    std::array<Circle, kMaxContactsPerSensor> circles; // the first objects.count set

    JointSearch(const ObjectSet& set, double r, const Frames& frames, int segment,
                int sensor_segment, double angle)
        : objects(set)
        , radius(r)
        , theta0(angle) {
        // The sensor sits at the end of its segment, v = (0, length, 0) in the joint's frame,
        // and turns about local x: (0, c l, s l) = a + c b + s d with a the joint, b and d its
        // frame's y and z axes times l.
        const Pose& joint = frames[segment];
        const Vec3 end = frames[sensor_segment + 1].position - joint.position;
        arm = glm::length(end);
        const Quat& q = joint.orientation;
        const Vec3 a = joint.position;
        const Vec3 b =
            arm * Vec3{2.0 * (q.x * q.y - q.w * q.z), 1.0 - 2.0 * (q.x * q.x + q.z * q.z),
                       2.0 * (q.y * q.z + q.w * q.x)};
        const Vec3 d = arm * Vec3{2.0 * (q.x * q.z + q.w * q.y), 2.0 * (q.y * q.z - q.w * q.x),
                                  1.0 - 2.0 * (q.x * q.x + q.y * q.y)};
        for (int i = 0; i < set.count; ++i) {
            const Pose& from_world = set.objectFromWorld(i);
            circles[static_cast<std::size_t>(i)] =
                Circle{from_world.apply(a), from_world.rotate(b), from_world.rotate(d)};
        }
    }

    // The largest turn that cannot cross tangency from a gap g: the sensor runs on a circle
    // of radius `arm` and a distance changes no faster than the point moving it.
    double safeTurn(double g) const { return arm > 0.0 ? std::abs(g) / arm : 0.0; }

    // phi - r of the sensor with the joint at `theta`: the smallest over the objects.
    double gap(JointAngles& /*angles*/, int /*joint*/, double theta) const {
        const double c = std::cos(theta - theta0);
        const double s = std::sin(theta - theta0);
        double d = 0.0;
        for (int i = 0; i < objects.count; ++i) {
            const Circle& k = circles[static_cast<std::size_t>(i)];
            const double here = signedDistanceLocal(
                objects.objects[static_cast<std::size_t>(i)]->shape, k.centre + c * k.u + s * k.w);
            d = i == 0 ? here : std::min(d, here);
        }
        return d - radius;
    }
};

// Moves joint `joint` from its current angle towards `limit` and returns the first angle
// where the gap reaches the sign wanted (>= 0 when unfolding out of the object, <= 0 when
// folding onto it), refined to tangency on the non-penetrating side.
// found = false when no sign change exists before the limit (unfolding then returns the
// least penetrating angle swept, folding the start).
// g_start: the gap at the start, which the caller has (its distance query at the sensor).
double tangentAngle(const JointSearch& s, JointAngles& angles, int joint, double limit,
                    bool to_outside, double tolerance, double g_start, bool& found) {
    const double start = angles[joint];
    // Unfolding decreases the angle, folding increases it; a joint already at or past the
    // limit in that direction stays where it is.
    const double dir = to_outside ? -1.0 : 1.0;
    found = false;
    if (!((limit - start) * dir > 0.0)) {
        return start; // at or past the limit, or a limit that is no number
    }
    limit = dir > 0.0 ? std::min(limit, start + kFullTurn) : std::max(limit, start - kFullTurn);
    auto reached = [to_outside](double g) { return to_outside ? g >= 0.0 : g <= 0.0; };
    double prev = start;
    double g_prev = g_start;
    double next = start;
    double g_next = g_prev;
    // Unfolding that cannot free the sensor keeps the least penetrating angle swept: the gap
    // need not grow monotonically up to the limit, and going deeper would defeat the purpose.
    double best = start;
    double best_gap = g_prev;
    for (int steps = 0; next != limit && steps < kMaxSweepSteps; ++steps) {
        // Sphere-tracing along the arc: far from tangency take the long safe turn.
        const double turn = std::max(kStep, s.safeTurn(g_prev));
        next = dir > 0.0 ? std::min(prev + turn, limit) : std::max(prev - turn, limit);
        g_next = s.gap(angles, joint, next);
        if (reached(g_next)) {
            found = true;
            break;
        }
        if (g_next > best_gap) {
            best_gap = g_next;
            best = next;
        }
        prev = next;
        g_prev = g_next;
    }
    if (!found) {
        return to_outside ? best : start;
    }
    // Bracket [inside (gap < 0), outside (gap >= 0)]; the answer is the outside end.
    double inside = to_outside ? prev : next;
    double g_in = to_outside ? g_prev : g_next;
    double outside = to_outside ? next : prev;
    double g_out = to_outside ? g_next : g_prev;
    if (g_in >= 0.0) {
        return inside; // folding landed exactly on tangency
    }
    // Regula falsi with the Illinois weighting: the gap is smooth along the arc, so this
    // converges in a few evaluations where bisection needs a dozen.
    double w_in = g_in;
    double w_out = g_out;
    int side = 0;
    for (int i = 0; i < kMaxBisections && g_out > tolerance; ++i) {
        double mid = outside - w_out * (outside - inside) / (w_out - w_in);
        if (!(mid > std::min(inside, outside) && mid < std::max(inside, outside))) {
            mid = 0.5 * (inside + outside);
        }
        const double gm = s.gap(angles, joint, mid);
        if (gm >= 0.0) {
            outside = mid;
            g_out = w_out = gm;
            w_in *= side == 1 ? 0.5 : 1.0;
            side = 1;
        } else {
            inside = mid;
            w_in = gm;
            w_out *= side == -1 ? 0.5 : 1.0;
            side = -1;
        }
    }
    return outside;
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
            const JointSearch search(set, r, frames, k, k, angles[joint]);
            angles[joint] =
                tangentAngle(search, angles, joint, lim.lower, true, tolerance, phi - r, found);
            outcome.limit_reached[sensor] = !found;
            refreshFrames(hand, world_from_wrist, angles, finger, k, frames, turns);
        }
    } else if (attached) {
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
