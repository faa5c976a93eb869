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
    int handCount() const override { return right_->handCount(); }
    model::Side side(int hand) const override {
        return right_->side(other(hand)) == model::Side::Left ? model::Side::Right
                                                              : model::Side::Left;
    }
    model::HandGeometry handGeometry(int hand) const override {
        return model::onSide(right_->handGeometry(other(hand)), side(hand));
    }
    std::vector<model::Object> scene() const override {
        std::vector<model::Object> objects = right_->scene();
        for (model::Object& o : objects) {
            o.world_from_object = model::mirrored(o.world_from_object);
        }
        return objects;
    }
    model::Pose worldFromTracker(double t, int hand) const override {
        return model::mirrored(right_->worldFromTracker(t, other(hand)));
    }
    model::JointAngles angles(double t, int hand) const override {
        return right_->angles(t, other(hand));
    }

private:
    // Hand h of the mirror image is the mirror of the other hand of a two-hand scenario, so
    // that hand 0 stays the right one.
    int other(int hand) const { return right_->handCount() - 1 - hand; }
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
