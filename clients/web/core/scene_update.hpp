// A frame as a foxglove.SceneUpdate: what a Foxglove-protocol viewer draws in 3D.
#pragma once

#include <utility>
#include <vector>

#include <foxglove/scene_update.pb.h>

#include "handd/v1/handd.pb.h"

namespace handd::web {

// A scene's shapes by object id, taken once a scene (the Welcome's, each SceneChanged's): each
// object of a frame finds its shape by a binary search, where a walk through the scene for each
// made an update of 16,384 objects 268 million comparisons (5 updates a second, a whole core).
class SceneShapes {
public:
    SceneShapes() = default;
    explicit SceneShapes(const v1::Scene& scene) { assign(scene); }
    void assign(const v1::Scene& scene);
    // The shape of the object `id` (of its last entry, should the scene name it twice), or null.
    const v1::Shape* find(int id) const;

private:
    std::vector<std::pair<int, v1::Shape>> by_id_; // sorted by id, stably
};

// Entities "hand0" (and "hand1"): every OpenXR joint a sphere, every bone between two joints a
// cylinder, every sensor a sphere coloured by its contact state and, in contact, an arrow along
// its normal; "objects": every object by its shape, coloured by its grasp. `frame` has every
// object (the client library's complete_objects), `welcome` the shapes and sensor radii, as of
// the frame (its scene replaced on SceneChanged), `shapes` its scene's. Frame id "world",
// handd's world axes. Every hand id the frame lacks gets a MATCHING_ID deletion.
void buildSceneUpdate(const v1::Welcome& welcome, const SceneShapes& shapes, const v1::Frame& frame,
                      foxglove::SceneUpdate& out);

} // namespace handd::web
