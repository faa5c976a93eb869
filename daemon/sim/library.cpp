// The named scenarios: the paper's experiments (Fig. 12, Fig. 13), pressing, carrying, a demo.
#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "daemon/sim/finger_scenarios.hpp"
#include "daemon/sim/mirror.hpp"
#include "daemon/sim/pinch.hpp"
#include "daemon/sim/placement.hpp"
#include "daemon/sim/script.hpp"
#include "daemon/sim/two_hands.hpp"
#include "model/motion.hpp"

namespace handd::sim {

using model::Vec3;

namespace {

model::Object makeObject(int id, model::ShapeKind kind, const Vec3& position,
                         const model::Quat& orientation) {
    model::Object o;
    o.id = id;
    o.shape.kind = kind;
    o.world_from_object = model::Pose{position, orientation};
    return o;
}

std::unique_ptr<Scenario> rollSphere() {
    const Pinch& pinch = defaultHandPinch(PinchedObject{0.025, 0.0});
    auto s = pinchAndRoll(pinch);
    s->name_ = "roll-sphere";
    s->description_ = "Fig. 13: a sphere pinched by thumb and index rolls as the tips move "
                      "in opposite directions";
    model::Object ball =
        makeObject(1, model::ShapeKind::Sphere, pinch.centre, model::Quat(1, 0, 0, 0));
    ball.shape.radius = pinch.radius;
    s->scene_.push_back(ball);
    return s;
}

std::unique_ptr<Scenario> orientCylinder() {
    const Pinch& pinch = defaultHandPinch(PinchedObject{0.012, 0.045});
    auto s = pinchAndRoll(pinch);
    s->name_ = "orient-cylinder";
    s->description_ = "Fig. 12: a thin cylinder held by thumb and index turns about its axis "
                      "under opposite tangential finger motions";
    model::Object rod = makeObject(1, model::ShapeKind::Cylinder, pinch.centre, pinch.orientation);
    rod.shape.radius = pinch.radius;
    rod.shape.half_height = 0.045;
    s->scene_.push_back(rod);
    return s;
}

// Both tips grip a sphere and move sideways together, 10 mm and back: a pinch moved rigidly
// carries the object with it, as far as the fingers go (Torsor::Mean; the paper's sums carry
// it twice as far).
std::unique_ptr<Scenario> pinchTranslate() {
    const Pinch& pinch = defaultHandPinch(PinchedObject{0.025, 0.0});
    const PinchMotion m;
    auto s = std::make_unique<ScriptedScenario>();
    s->name_ = "pinch-translate";
    s->description_ = "Thumb and index grip a sphere and move sideways together: it follows "
                      "them one to one";
    s->base_angles = pinch.angles;
    s->tracks.push_back(
        {pinch.open, {{0.0, m.open}, {0.8, m.squeeze}, {4.4, m.squeeze}, {5.0, m.open}}});
    s->tracks.push_back(
        {pinch.slide, {{0.0, 0.0}, {1.2, 0.0}, {2.4, m.travel}, {2.8, m.travel}, {4.0, 0.0}}});
    model::Object ball =
        makeObject(1, model::ShapeKind::Sphere, pinch.centre, model::Quat(1, 0, 0, 0));
    ball.shape.radius = pinch.radius;
    s->scene_.push_back(ball);
    s->duration_ = 5.5;
    return s;
}

// The pinch of Fig. 13 with the index alone stroking the sphere, 10 mm along its surface:
// fast (10 mm in 0.15 s, some 7 cm/s: µ over tau = 50 ms near 1 at 3 mm deep), so it slides
// and the sphere hardly turns; then, gripping again, slowly (10 mm in 1.5 s: µ near 0.1), so it
// holds and rolls the sphere on the still thumb. Under the paper's per-step µ the fast stroke
// would hold at 100 Hz (µ near 0.2) and slide at 20 Hz: this is the case where that shows.
std::unique_ptr<Scenario> slideSphere() {
    const Pinch& pinch = defaultHandPinch(PinchedObject{0.025, 0.0});
    const PinchMotion m;
    auto s = std::make_unique<ScriptedScenario>();
    s->name_ = "slide-sphere";
    s->description_ = "The index strokes a pinched sphere fast (it slides over it), then slowly "
                      "(it holds and rolls it on the thumb)";
    s->base_angles = pinch.angles;
    s->tracks.push_back({pinch.open,
                         {{0.0, m.open},
                          {0.8, m.squeeze},
                          {1.8, m.squeeze},
                          {2.3, m.open},
                          {2.8, m.open},
                          {3.4, m.squeeze},
                          {5.6, m.squeeze},
                          {6.1, m.open}}});
    s->tracks.push_back({pinch.stroke,
                         {{0.0, 0.0},
                          {1.2, 0.0},
                          {1.35, m.travel},
                          {2.3, m.travel},
                          {2.8, 0.0},
                          {3.8, 0.0},
                          {5.3, m.travel},
                          {6.1, m.travel},
                          {6.6, 0.0}}});
    model::Object ball =
        makeObject(1, model::ShapeKind::Sphere, pinch.centre, model::Quat(1, 0, 0, 0));
    ball.shape.radius = pinch.radius;
    s->scene_.push_back(ball);
    s->duration_ = 7.0;
    return s;
}

std::unique_ptr<Scenario> graspAndCarry() {
    const Pinch& pinch = defaultHandPinch(PinchedObject{0.02, 0.0});
    auto s = std::make_unique<ScriptedScenario>();
    s->name_ = "grasp-and-carry";
    s->description_ = "Thumb and index grip a sphere for a secure grasp; the wrist carries it "
                      "10 cm and turns it, then lets it go";
    s->base_angles = pinch.angles;
    s->tracks.push_back({pinch.open, {{0.0, 0.010}, {0.8, -0.0025}, {3.4, -0.0025}, {4.0, 0.010}}});
    s->path = {{0.0, Vec3(0.0), Vec3(0.0)},
               {1.2, Vec3(0.0), Vec3(0.0)},
               {3.0, Vec3(0.10, 0.02, 0.03), Vec3(0.0, 0.0, 0.6)},
               {4.2, Vec3(0.10, 0.02, 0.03), Vec3(0.0, 0.0, 0.6)},
               {5.4, Vec3(0.0), Vec3(0.0)}};
    model::Object ball =
        makeObject(1, model::ShapeKind::Sphere, pinch.centre, model::Quat(1, 0, 0, 0));
    ball.shape.radius = pinch.radius;
    s->scene_.push_back(ball);
    s->duration_ = 6.0;
    return s;
}

std::unique_ptr<Scenario> stillHand() {
    const Pinch& pinch = defaultHandPinch(PinchedObject{0.025, 0.0});
    auto s = std::make_unique<ScriptedScenario>();
    s->name_ = "still-hand";
    s->description_ = "Thumb and index rest deep inside a sphere and do not move: nothing moves";
    s->base_angles = pinch.angles;
    s->tracks.push_back({pinch.open, {{0.0, -0.004}}});
    model::Object ball =
        makeObject(1, model::ShapeKind::Sphere, pinch.centre, model::Quat(1, 0, 0, 0));
    ball.shape.radius = pinch.radius;
    s->scene_.push_back(ball);
    s->duration_ = 10.0;
    return s;
}

// Scenarios side by side, `spacing` apart along x, played in turn; the hands hop between
// stations while their fingers are open (every part starts and ends open). A hand that a part
// does not have waits beside its station, open, out of every part's reach.
class Sequence : public Scenario {
public:
    Sequence(std::string_view name, std::string_view description,
             std::vector<std::unique_ptr<Scenario>> parts, double spacing)
        : name_(name)
        , description_(description)
        , parts_(std::move(parts)) {
        double start = 0.0;
        for (std::size_t i = 0; i < parts_.size(); ++i) {
            start_.push_back(start);
            start += parts_[i]->duration();
            station_.push_back(model::Pose{Vec3(spacing * static_cast<double>(i), 0.0, 0.0),
                                           model::Quat(1, 0, 0, 0)});
        }
        duration_ = start;
    }
    using Scenario::angles;
    using Scenario::side;
    using Scenario::worldFromTracker;
    std::string_view name() const override { return name_; }
    std::string_view description() const override { return description_; }
    double duration() const override { return duration_; }
    int handCount() const override {
        int most = 1;
        for (const auto& part : parts_) {
            most = std::max(most, part->handCount());
        }
        return most;
    }
    model::Side side(int hand) const override { return with(hand).side(hand); }
    model::HandGeometry handGeometry(int hand) const override {
        // The parts' hands may differ in their palm sensors: the hand has every part's.
        model::HandGeometry most = with(hand).handGeometry(hand);
        for (const auto& part : parts_) {
            if (hand >= part->handCount()) {
                continue;
            }
            model::HandGeometry g = part->handGeometry(hand);
            if (g.sensor_count > most.sensor_count) {
                most = g;
            }
        }
        return most;
    }
    std::vector<model::Object> scene() const override {
        std::vector<model::Object> all;
        for (std::size_t i = 0; i < parts_.size(); ++i) {
            for (model::Object o : parts_[i]->scene()) {
                o.id = static_cast<int>(10 * (i + 1)) + o.id;
                o.world_from_object = station_[i] * o.world_from_object;
                all.push_back(o);
            }
        }
        return all;
    }
    model::Pose worldFromTracker(double t, int hand) const override {
        const std::size_t i = part(t);
        if (hand >= parts_[i]->handCount()) {
            return station_[i] * model::Pose{Vec3(0.0, -0.5, 0.3), model::Quat(1, 0, 0, 0)};
        }
        return station_[i] * parts_[i]->worldFromTracker(t - start_[i], hand);
    }
    model::JointAngles angles(double t, int hand) const override {
        const std::size_t i = part(t);
        if (hand >= parts_[i]->handCount()) {
            return restPosture(handGeometry(hand));
        }
        return parts_[i]->angles(t - start_[i], hand);
    }

private:
    // The first part that has `hand`.
    const Scenario& with(int hand) const {
        for (const auto& part : parts_) {
            if (hand < part->handCount()) {
                return *part;
            }
        }
        return *parts_.front();
    }
    std::size_t part(double t) const {
        const double local = std::fmod(std::max(t, 0.0), duration_);
        std::size_t i = parts_.size() - 1;
        while (i > 0 && local < start_[i]) {
            --i;
        }
        return i;
    }
    std::string name_;
    std::string description_;
    std::vector<std::unique_ptr<Scenario>> parts_;
    std::vector<double> start_;
    std::vector<model::Pose> station_;
    double duration_ = 0.0;
};

// The four manipulations side by side, 40 cm apart.
std::unique_ptr<Scenario> demo() {
    std::vector<std::unique_ptr<Scenario>> parts;
    parts.push_back(rollSphere());
    parts.push_back(orientCylinder());
    parts.push_back(pressRelease());
    parts.push_back(graspAndCarry());
    return std::make_unique<Sequence>(
        "demo", "roll-sphere, orient-cylinder, press-release and grasp-and-carry in turn",
        std::move(parts), 0.4);
}

// The three two-hand scenarios side by side, 60 cm apart (their hands reach 15 cm to either
// side of their station).
std::unique_ptr<Scenario> demoTwoHands() {
    std::vector<std::unique_ptr<Scenario>> parts;
    parts.push_back(handOver());
    parts.push_back(boxCarry());
    parts.push_back(rollHeld());
    return std::make_unique<Sequence>("demo-two-hands",
                                      "hand-over, box-carry and roll-held in turn, two hands",
                                      std::move(parts), 0.6);
}

// What `make run` plays: the four one-hand manipulations (the left hand waiting aside), then
// the three two-hand ones, 60 cm apart.
std::unique_ptr<Scenario> demoTour() {
    std::vector<std::unique_ptr<Scenario>> parts;
    parts.push_back(rollSphere());
    parts.push_back(orientCylinder());
    parts.push_back(pressRelease());
    parts.push_back(graspAndCarry());
    parts.push_back(handOver());
    parts.push_back(boxCarry());
    parts.push_back(rollHeld());
    return std::make_unique<Sequence>(
        "demo-tour", "demo's four one-hand manipulations, then demo-two-hands' three, in turn",
        std::move(parts), 0.6);
}

// The registry: every scenario by name, in the order --help and the docs list them.
struct Entry {
    std::string_view name;
    std::unique_ptr<Scenario> (*make)();
};
constexpr std::array<Entry, 14> kScenarios{{
    {"roll-sphere", rollSphere},
    {"orient-cylinder", orientCylinder},
    {"pinch-translate", pinchTranslate},
    {"press-release", [] { return std::unique_ptr<Scenario>(pressRelease()); }},
    {"press-two-boxes", [] { return std::unique_ptr<Scenario>(pressTwoBoxes()); }},
    {"slide-sphere", slideSphere},
    {"grasp-and-carry", graspAndCarry},
    {"still-hand", stillHand},
    {"demo", demo},
    {"hand-over", handOver},
    {"box-carry", boxCarry},
    {"roll-held", rollHeld},
    {"demo-two-hands", demoTwoHands},
    {"demo-tour", demoTour},
}};

constexpr std::array<std::string_view, kScenarios.size()> kNames = [] {
    std::array<std::string_view, kScenarios.size()> out{};
    for (std::size_t i = 0; i < kScenarios.size(); ++i)
        out[i] = kScenarios[i].name;
    return out;
}();

} // namespace

std::span<const std::string_view> scenarioNames() {
    return kNames;
}

std::unique_ptr<Scenario> makeScenario(std::string_view name) {
    for (const Entry& e : kScenarios)
        if (e.name == name)
            return e.make();
    return nullptr;
}

std::unique_ptr<Scenario> makeScenario(std::string_view name, model::Side side) {
    auto right = makeScenario(name);
    return side == model::Side::Left ? mirror(std::move(right)) : std::move(right);
}

} // namespace handd::sim
