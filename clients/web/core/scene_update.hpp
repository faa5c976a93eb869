// A frame as a foxglove.SceneUpdate: what a Foxglove-protocol viewer draws in 3D.
#pragma once

#include <foxglove/scene_update.pb.h>

#include "handd/v1/handd.pb.h"

namespace handd::web {

// Entities "hand0" (and "hand1"): every OpenXR joint a sphere, every bone between two joints a
// cylinder, every sensor a sphere coloured by its contact state and, in contact, an arrow along
// its normal; "objects": every object by its shape, coloured by its grasp. `frame` has every
// object (the client library's complete_objects), `welcome` the shapes and sensor radii, as of
// the frame (its scene replaced on SceneChanged). Frame id "world", handd's world axes.
void buildSceneUpdate(const v1::Welcome& welcome, const v1::Frame& frame,
                      foxglove::SceneUpdate& out);

} // namespace handd::web
