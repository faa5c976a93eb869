// A scenario played by the other hand: the mirror image of a right-handed one.
#include "daemon/sim/mirror.hpp"

namespace handd::sim {
namespace {

class Mirrored final : public Scenario {
public:
    explicit Mirrored(std::unique_ptr<Scenario> right)
        : right_(std::move(right)) {}
    std::string_view name() const override { return right_->name(); }
    std::string_view description() const override { return right_->description(); }
    double duration() const override { return right_->duration(); }
    model::Side side() const override {
        return right_->side() == model::Side::Left ? model::Side::Right : model::Side::Left;
    }
    std::vector<model::Object> scene() const override {
        std::vector<model::Object> objects = right_->scene();
        for (model::Object& o : objects) {
            o.world_from_object = model::mirrored(o.world_from_object);
        }
        return objects;
    }
    model::Pose worldFromTracker(double t) const override {
        return model::mirrored(right_->worldFromTracker(t));
    }
    model::JointAngles angles(double t) const override { return right_->angles(t); }

private:
    std::unique_ptr<Scenario> right_;
};

} // namespace

std::unique_ptr<Scenario> mirror(std::unique_ptr<Scenario> right) {
    if (!right) {
        return nullptr;
    }
    return std::make_unique<Mirrored>(std::move(right));
}

} // namespace handd::sim
