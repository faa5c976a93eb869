// Broad phase of the step: the objects the hand can touch this tick, in index order.
#pragma once

#include "model/model.hpp"

namespace handd::model {

// Radius about the wrist that holds every sensor's sphere in any posture: a finger's sensor
// lies no farther from the wrist than its finger's base plus the segments up to it, whatever
// the angles. +inf when the geometry is not a rigid chain of unit rotations (no culling).
double handReach(const HandGeometry& hand);

// Fills state.near with the objects whose bounding sphere comes within a hand's reach of its
// wrist, every object a sensor of either hand holds a contact with and every object in a
// secure grasp (only those can move in the step), in increasing index order. Called before
// the carry, from each hand's world_from_wrist (HandState) and the result's measured postures.
// Without a trustworthy reach (non-finite measured sensors, a wrist rotation that is not a unit
// quaternion) every object is a candidate.
void findNearObjects(const Model& model, State& state, int hands, const TickResult& result);

// The next mark of a stamp array: a value no entry holds (on wrap-around, every entry is
// cleared first).
std::uint32_t nextMark(std::vector<std::uint32_t>& stamps, std::uint32_t& mark);

// Fills list[first, ...) with objects, each once however often it is added: its stamp is set
// to `mark` when it is added (a mark from nextMark(), or the same one to extend a list).
class MarkedList {
public:
    MarkedList(std::vector<int>& list, std::vector<std::uint32_t>& stamps, std::uint32_t mark,
               int first = 0)
        : list_(list)
        , stamps_(stamps)
        , mark_(mark)
        , count_(first) {}
    void add(int o) {
        std::uint32_t& stamp = stamps_[static_cast<std::size_t>(o)];
        if (stamp != mark_) {
            stamp = mark_;
            list_[static_cast<std::size_t>(count_++)] = o;
        }
    }
    int count() const { return count_; }

private:
    std::vector<int>& list_;
    std::vector<std::uint32_t>& stamps_;
    std::uint32_t mark_;
    int count_;
};

// The scene as this tick's queries see it: the objects, their radii, the broad phase's list.
SceneView nearScene(const State& state);

// Beside a loop over every object in index order: next(o), called for o = 0, 1, 2, ... in
// turn, says whether o is a candidate this tick (always true with the broad phase off).
class NearCursor {
public:
    explicit NearCursor(const State& state)
        : near_(nearScene(state)) {}
    bool next(std::size_t o) {
        if (!near_.culled) {
            return true;
        }
        if (at_ < near_.candidates.size() && static_cast<std::size_t>(near_.candidates[at_]) == o) {
            ++at_;
            return true;
        }
        return false;
    }

private:
    SceneView near_;
    std::size_t at_ = 0;
};

} // namespace handd::model
