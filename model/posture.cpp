// Joint-space posture correction (§5 of the paper, docs/contact-model.md §6), base to tip.
#include "model/posture.hpp"

#include "model/joint_search.hpp"

#include <algorithm>
#include <bit>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <optional>

namespace handd::model {

namespace {

using joint_search::canTurn;
using joint_search::Frames;
using joint_search::JointSearch;
using joint_search::ObjectSet;
using joint_search::TangentSearch;

const PostureTarget kFreeTarget{}; // a sensor beyond `targets`

// What a pass over the fingers keeps: the half turns of the joints as it last set them, so
// that each chain takes a sin and cos only for the joints it turned (the same values, bit for
// bit), starting from the measured posture's; and the frames openLaterally() tries.
struct PassScratch {
    explicit PassScratch(const JointTurnCache* measured)
        : turns(measured != nullptr ? *measured : JointTurnCache{}) {}
    JointTurnCache turns;
    Frames trial;
    InverseMemo inverse; // no object moves in the pass
};

// After joint kFlex0 + k of `finger` changed: the frames from segment k on (all of them for
// k = 0, whose joint follows the abduction).
void refreshFrames(const HandGeometry& hand, FingerRoot& root, const JointAngles& angles,
                   int finger, int k, Frames& frames, JointTurnCache& turns) {
    if (k == 0) {
        fingerKinematics(hand, root, angles, finger, frames, turns);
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
// `phi`: the set's distance at the sensor, which the caller has; a kept trial leaves it the
// distance where the trial moved the sensor. The proximal sensors' depths are taken only for a
// trial that frees this sensor, and no further than the first one deeper than before: the
// answer is the same as with every depth taken (a NaN depth counts for neither, as in
// proximalPenetration()'s max).
// True when it kept the trial (every frame of the finger moved).
bool openLaterally(const HandGeometry& hand, FingerRoot& root, const SceneView& scene,
                   const ObjectSet& object, const Vec3& desired, int finger, int k, double radius,
                   double& phi, JointAngles& angles, Frames& frames, Frames& trial,
                   JointTurnCache& turns, const Depths& depths) {
    const FingerGeometry& g = hand.fingers[finger];
    const Pose& world_from_base = root.worldFromBase();
    const Vec3 axis = world_from_base.rotate(Vec3{0.0, 0.0, 1.0});
    const Vec3 centre = frames[k + 1].position;
    const Vec3 arm = centre - world_from_base.position;
    const Vec3 radial = arm - glm::dot(arm, axis) * axis;
    const double distance = glm::length(radial);
    if (distance < 1e-9) {
        return false;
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
        return false;
    }
    const double before_self = radius - phi;
    angles[joint] = new_angle;
    fingerKinematics(hand, root, angles, finger, trial, turns);
    const double after = object.distance(trial[k + 1].position);
    const double after_self = radius - after;
    bool keep = after_self < before_self;
    if (keep) {
        const double before_prox = proximalPenetration(scene, hand, frames, finger, 0, k, depths);
        for (int j = 0; j < k && keep; ++j) {
            keep = !(depths(scene, hand, finger, j, trial[j + 1].position) > before_prox);
        }
    }
    if (keep) {
        frames = trial;
        phi = after;
    } else {
        angles[joint] = old_angle;
    }
    return keep;
}

// The objects a sensor at `centre` is corrected out of (see ObjectSet), into `set`; empty
// when none.
void objectsToClear(const SceneView& scene, const PostureTarget& target, const Vec3& centre,
                    double r, bool attached, InverseMemo& memo, ObjectSet& set) {
    set.count = 0;
    if (attached) {
        set.add(scene.objects[static_cast<std::size_t>(target.object)], memo);
        for (int i = 0; i < target.also_count; ++i) {
            const int o = target.also[static_cast<std::size_t>(i)];
            if (o >= 0 && o < static_cast<int>(scene.objects.size())) {
                set.add(scene.objects[static_cast<std::size_t>(o)], memo);
            }
        }
        return;
    }
    double phi = 0.0;
    const int deepest = deepestPenetratedIn(scene, centre, r, phi);
    if (deepest < 0) {
        return;
    }
    set.add(scene.objects[static_cast<std::size_t>(deepest)], memo);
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
            set.add(scene.objects[o], memo);
        }
    });
}

// One sensor's correction between its two halves: what beginSensor() decided, and the root
// find it started, which the pass advances beside the other fingers' (see TangentSearch).
struct SensorFix {
    enum class Kind : unsigned char { None, Unfold, Fold };
    Kind kind = Kind::None;
    bool searching = false; // `tangent` was started (its joint could move)
    bool opened = false;    // a lateral opening moved the finger
    int sensor = 0;
    int joint = 0;
    double start = 0.0; // the joint's angle before the root find
    ObjectSet set;      // `search` refers to it: a SensorFix stays where it is
    std::optional<JointSearch> search;
    TangentSearch tangent;
};

// The first half of one sensor of one finger (one iteration of the paper's inner loop): the
// objects to clear, the lateral opening, and the root find that unfolds or folds its joint.
void beginSensor(const HandGeometry& hand, FingerRoot& root, const SceneView& scene,
                 const PostureTarget& target, int finger, int k, double tolerance,
                 JointAngles& angles, Frames& frames, Frames& trial, JointTurnCache& turns,
                 InverseMemo& memo, const Depths& depths, SensorFix& fix) {
    fix.kind = SensorFix::Kind::None;
    fix.searching = false;
    fix.opened = false;
    fix.sensor = fingerSensorIndex(finger, k);
    const double r = hand.sensors[fix.sensor].radius;
    const Vec3 centre = frames[k + 1].position;
    const bool attached = target.state != SensorState::Free && target.object >= 0 &&
                          target.object < static_cast<int>(scene.objects.size());
    ObjectSet& set = fix.set;
    objectsToClear(scene, target, centre, r, attached, memo, set);
    if (set.count == 0) {
        return; // a FREE sensor touching nothing
    }
    double phi = set.distance(centre);
    fix.joint = jointIndex(finger, kFlex0 + k);
    const JointLimit& lim = hand.fingers[finger].limits[kFlex0 + k];

    if (phi < r) {
        if (hand.fingers[finger].lateral_opening) {
            // A FREE sensor has no exact correction: push it out along the local normal of
            // the deepest object. An attached one realises its primary contact's.
            Vec3 desired = target.corrected_centre;
            if (!attached) {
                const SurfaceQuery q = query(*set.objects[0], set.objectFromWorld(0), centre);
                desired = q.closest + r * q.normal;
            }
            fix.opened = openLaterally(hand, root, scene, set, desired, finger, k, r, phi, angles,
                                       frames, trial, turns, depths);
        }
        if (phi < r) {
            // A joint at its limit cannot unfold (no search to build).
            fix.kind = SensorFix::Kind::Unfold;
            fix.start = angles[fix.joint];
            if (canTurn(fix.start, lim.lower, true)) {
                fix.search.emplace(set, r, frames, k, k, fix.start);
                fix.tangent.start(*fix.search, fix.start, lim.lower, true, tolerance, phi - r);
                fix.searching = true;
            }
        }
    } else if (attached && canTurn(angles[fix.joint], lim.upper, false)) {
        fix.kind = SensorFix::Kind::Fold;
        fix.start = angles[fix.joint];
        fix.search.emplace(set, r, frames, k, k, fix.start);
        fix.tangent.start(*fix.search, fix.start, lim.upper, false, tolerance, phi - r);
        fix.searching = true;
    }
}

// The second half, once its root find has ended: the joint's new angle and the frames after it.
void finishSensor(const HandGeometry& hand, FingerRoot& root, int finger, int k,
                  const SensorFix& fix, JointAngles& angles, Frames& frames, JointTurnCache& turns,
                  PostureOutcome& outcome) {
    const bool found = fix.searching && fix.tangent.found();
    if (fix.kind == SensorFix::Kind::Unfold) {
        if (fix.searching) {
            angles[fix.joint] = fix.tangent.angle();
        }
        outcome.limit_reached[fix.sensor] = !found;
        // A search that leaves its angle as it was leaves the frames as they are.
        if (std::bit_cast<std::uint64_t>(angles[fix.joint]) !=
            std::bit_cast<std::uint64_t>(fix.start)) {
            refreshFrames(hand, root, angles, finger, k, frames, turns);
        }
    } else if (fix.kind == SensorFix::Kind::Fold && found) {
        // Fold onto the surface; with no tangency before the upper limit the joint stays put,
        // so folding never swings a finger at an object it cannot reach.
        angles[fix.joint] = fix.tangent.angle();
        refreshFrames(hand, root, angles, finger, k, frames, turns);
    }
}

// What the pass knows of a sensor's depth at its frames, from its fix: that it is clear of the
// objects it was corrected out of (or, touching nothing, of every object), so that the check of
// the pass's last stage takes no distance to them. Exact where the fix took the distance at
// those frames (phi >= r); where a root find moved the joint, its gap along the circle at the
// end was at least kClearMargin: the circle's arithmetic and the kinematics' give the same point
// to some 1e-16 m, a million times less. A lateral opening of a later sensor, which moves the
// whole finger, forgets the claims of the sensors before it.
struct Clearance {
    enum class Kind : unsigned char { Unknown, OfSet, OfAll };
    static constexpr double kClearMargin = 1e-9; // m
    Kind kind = Kind::Unknown;
    int count = 0;
    std::array<const Object*, kMaxContactsPerSensor> objects;

    static Clearance after(const SensorFix& fix) {
        Clearance c;
        const bool moved_clear =
            fix.searching && fix.tangent.found() && fix.tangent.endGap() >= kClearMargin;
        const bool set_clear =
            fix.kind == SensorFix::Kind::None || // phi >= r at these frames (or nothing near)
            (fix.kind == SensorFix::Kind::Fold && !(fix.searching && fix.tangent.found())) ||
            moved_clear;
        if (!set_clear) {
            return c;
        }
        if (fix.set.count == 0) {
            c.kind = Kind::OfAll; // deepestPenetratedIn() found nothing at these frames
            return c;
        }
        c.kind = Kind::OfSet;
        c.count = fix.set.count;
        std::copy_n(fix.set.objects.begin(), fix.set.count, c.objects.begin());
        return c;
    }
    bool has(const Object* o) const {
        for (int i = 0; i < count; ++i) {
            if (objects[static_cast<std::size_t>(i)] == o) {
                return true;
            }
        }
        return false;
    }
};

// penetrationIn() of a sensor with what `clear` knows of it: the same value, the objects it is
// known clear of left out of the search for the deepest (they could not be it). Debug builds
// check the claim against the whole query.
double knownDepth(const SceneView& scene, const HandGeometry& hand, int finger, int k,
                  const Vec3& centre, const Depths& depths, const Clearance& clear) {
    double depth = 0.0;
    if (clear.kind == Clearance::Kind::Unknown) {
        return depths(scene, hand, finger, k, centre);
    }
    const double r = hand.sensors[static_cast<std::size_t>(fingerSensorIndex(finger, k))].radius;
    if (clear.kind == Clearance::Kind::OfSet) {
        double distance = r;
        const int best = deepestPenetratedExcept(scene, centre, r, distance,
                                                 [&](const Object& o) { return clear.has(&o); });
        depth = best < 0 ? 0.0 : std::max(0.0, r - distance); // as penetrationIn()
    }
    assert(std::bit_cast<std::uint64_t>(depth) ==
           std::bit_cast<std::uint64_t>(penetrationIn(scene, centre, r)));
    return depth;
}

// Takes the started root finds' evaluations in turn, one each a round, until all have ended.
void runSearches(std::span<SensorFix> fixes) {
    for (bool any = true; any;) {
        any = false;
        for (SensorFix& fix : fixes) {
            if (fix.searching && !fix.tangent.done()) {
                fix.tangent.advance();
                any = true;
            }
        }
    }
}

// One finger's pass: its frames and joints as the pass leaves them, stage by stage.
struct FingerPass {
    int first = -1; // the non-FREE sensor closest to the base, -1: the finger is left alone
    FingerRoot root;
    Frames* frames = nullptr; // the corrected pose's bones of the finger, worked on in place
    std::array<Clearance, kSensorsPerFinger> clear; // each sensor's at `frames`, from its fix
    double measured_worst = 0.0;
    // stage[m]: the finger's joints after m sensors of the pass (stage[0]: measured).
    std::array<std::array<double, kJointsPerFinger>, kSensorsPerFinger + 1> stage;
    int stages = 0;

    void save(int finger, const JointAngles& corrected) {
        std::copy_n(&corrected[jointIndex(finger, 0)], kJointsPerFinger, stage[stages].begin());
        ++stages;
    }
};

// The pass over the fingers that have a non-FREE sensor (`fingers`, set up by the caller,
// each working on its bones in the corrected pose).
void passOverFingers(const HandGeometry& hand, const SceneView& scene,
                     std::span<const PostureTarget> targets, double tol, const Depths& depths,
                     PassScratch& pass, std::array<FingerPass, kFingers>& fingers,
                     JointAngles& corrected, PostureOutcome& outcome) {
    JointTurnCache& turns = pass.turns;
    Frames& trial = pass.trial;
    // Sensor k of every finger, then k + 1: a finger's sensors in order, base to tip, as the
    // paper's loop takes them, and the fingers' root finds of one k side by side. A finger's
    // correction reads only its own joints and frames (and the turns of its own joints), so
    // the order across fingers changes no value.
    std::array<SensorFix, kFingers> fixes;
    for (int k = 0; k < kSensorsPerFinger; ++k) {
        for (int f = 0; f < kFingers; ++f) {
            FingerPass& finger = fingers[f];
            if (finger.first < 0 || k < finger.first) {
                fixes[f].searching = false; // nothing for runSearches() this k
                continue;
            }
            const int s = fingerSensorIndex(f, k);
            const PostureTarget& target =
                s < static_cast<int>(targets.size()) ? targets[s] : kFreeTarget;
            beginSensor(hand, finger.root, scene, target, f, k, tol, corrected, *finger.frames,
                        trial, turns, pass.inverse, depths, fixes[f]);
            if (fixes[f].opened) {
                for (int j = 0; j < k; ++j) {
                    finger.clear[j] = Clearance{};
                }
            }
        }
        runSearches(fixes);
        for (int f = 0; f < kFingers; ++f) {
            FingerPass& finger = fingers[f];
            if (finger.first < 0 || k < finger.first) {
                continue;
            }
            finishSensor(hand, finger.root, f, k, fixes[f], corrected, *finger.frames, turns,
                         outcome);
            finger.clear[k] = Clearance::after(fixes[f]);
            finger.save(f, corrected);
        }
    }
    for (int f = 0; f < kFingers; ++f) {
        FingerPass& finger = fingers[f];
        if (finger.first < 0) {
            continue;
        }
        Frames& frames = *finger.frames;
        const int first = finger.first;
        const int stages = finger.stages;
        // A proximal fix can push a distal sensor deeper than anything measured, and that
        // sensor's own joint may be unable to free it: keep the latest stage of the pass that
        // penetrates no more than the measured finger, and flag the sensors it leaves colliding.
        // The pass leaves `frames` at its last stage, so that one needs no kinematics.
        for (int m = stages - 1; m >= 0; --m) {
            if (m < stages - 1) {
                for (int j = 0; j < kJointsPerFinger; ++j) {
                    corrected[jointIndex(f, j)] = finger.stage[m][j];
                }
                fingerKinematics(hand, finger.root, corrected, f, frames, turns);
            }
            std::array<double, kSensorsPerFinger> depth{};
            double worst = 0.0; // as proximalPenetration() takes it
            for (int k = 0; k < kSensorsPerFinger; ++k) {
                // The fixes' claims hold for the frames the pass left (its last stage).
                depth[k] = m == stages - 1 ? knownDepth(scene, hand, f, k, frames[k + 1].position,
                                                        depths, finger.clear[k])
                                           : depths(scene, hand, f, k, frames[k + 1].position);
                worst = std::max(worst, depth[k]);
            }
            if (m == 0 || worst <= finger.measured_worst) {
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
                        const JointTurnCache* measured_turns, const FingerRoots* measured_roots,
                        std::span<const double> measured_depth) {
    const Pose& world_from_wrist = measured_pose.world_from_wrist;
    corrected = measured;
    corrected_pose = measured_pose; // the fingers the pass leaves alone, and the palm
    outcome = PostureOutcome{};
    const double tol = std::max(tolerance, 1e-9);
    const Depths depths{measured_pose, measured_depth};
    // The non-FREE sensor closest to the base starts a finger's pass (-1: none). A free hand's
    // step builds nothing of the pass.
    std::array<int, kFingers> first{};
    bool any = false;
    for (int f = 0; f < kFingers; ++f) {
        first[f] = -1;
        for (int k = 0; k < kSensorsPerFinger && first[f] < 0; ++k) {
            const int s = fingerSensorIndex(f, k);
            if (s < static_cast<int>(targets.size()) && targets[s].state != SensorState::Free) {
                first[f] = k;
            }
        }
        any = any || first[f] >= 0;
    }
    if (any) {
        PassScratch pass(measured_turns);
        std::array<FingerPass, kFingers> fingers;
        for (int f = 0; f < kFingers; ++f) {
            FingerPass& finger = fingers[f];
            finger.first = first[f];
            if (finger.first < 0) {
                continue;
            }
            finger.root = measured_roots != nullptr ? (*measured_roots)[static_cast<std::size_t>(f)]
                                                    : FingerRoot(hand, world_from_wrist, f);
            finger.frames = &corrected_pose.bone[f]; // the measured bones, copied above
            finger.measured_worst =
                proximalPenetration(scene, hand, *finger.frames, f, 0, kSensorsPerFinger, depths);
            finger.save(f, corrected);
        }
        passOverFingers(hand, scene, targets, tol, depths, pass, fingers, corrected, outcome);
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
