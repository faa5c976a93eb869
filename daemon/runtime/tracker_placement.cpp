// The tracker in the scene: the transmitter's pose, the driver's position unit, the hemisphere.
#include "daemon/runtime/tracker_placement.hpp"

namespace handd::runtime {

model::Pose worldFromSensor(const TrackerPlacement& placement, const drivers::TrackerSample& s) {
    model::Vec3 p(s.position[0], s.position[1], s.position[2]);
    p *= placement.metres_per_unit;
    if (placement.hemisphere && glm::dot(p, *placement.hemisphere) < 0.0)
        p = -p;
    model::Quat q(s.orientation[0], s.orientation[1], s.orientation[2], s.orientation[3]);
    const double norm = glm::length(q);
    q = norm > 1e-9 ? q / norm : model::Quat(1.0, 0.0, 0.0, 0.0);
    return placement.world_from_transmitter * model::Pose{p, q};
}

} // namespace handd::runtime
