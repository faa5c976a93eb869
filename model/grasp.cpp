// The interactive grasping automaton of §2.2 (Fig. 2): FREE_HAND, GRASPING, SECURE_GRASP.
#include "model/grasp.hpp"

namespace handd::model {

void updateGrasp(GraspMemory& memory, const GraspEvidence& evidence, double t,
                 const Params& params) {
    switch (memory.state) {
    case GraspState::FreeHand:
        if (!evidence.spheres_meet) {
            return;
        }
        memory.state = GraspState::Grasping;
        memory.durable_since = -1.0;
        [[fallthrough]]; // the same tick may already start the durable-contact clock
    case GraspState::Grasping:
        if (!evidence.spheres_meet) {
            memory = GraspMemory{};
            return;
        }
        if (!evidence.thumb_and_finger) {
            memory.durable_since = -1.0;
            return;
        }
        if (memory.durable_since < 0.0) {
            memory.durable_since = t;
        }
        if (t - memory.durable_since >= params.t_durable && !evidence.held_by_other) {
            memory.state = GraspState::SecureGrasp;
            memory.lost_since = -1.0;
        }
        return;
    case GraspState::SecureGrasp:
        if (evidence.thumb_and_finger) {
            memory.lost_since = -1.0;
            return;
        }
        if (memory.lost_since < 0.0) {
            memory.lost_since = t;
        }
        if (t - memory.lost_since >= params.t_release) {
            memory.state = GraspState::Grasping;
            memory.durable_since = -1.0;
            memory.lost_since = -1.0;
        }
        return;
    }
}

} // namespace handd::model
