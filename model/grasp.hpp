// The interactive grasping automaton of §2.2 (Fig. 2): FREE_HAND, GRASPING, SECURE_GRASP.
#pragma once

#include "model/model.hpp"

namespace handd::model {

// What one tick tells the automaton about one object.
struct GraspEvidence {
    bool spheres_meet = false;     // hand and object bounding spheres intersect
    bool thumb_and_finger = false; // thumb + another finger in CORRECTION/CONTACT on it
    // Another hand holds the object securely: this hand may not, so it waits in GRASPING with
    // its durable-contact clock running, and takes the object the tick the holder lets go.
    bool held_by_other = false;
};

// Advances one object's automaton to time t.
void updateGrasp(GraspMemory& memory, const GraspEvidence& evidence, double t,
                 const Params& params);

} // namespace handd::model
