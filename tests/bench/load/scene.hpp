// A large scene for the daemon under load: a scenario's own objects and static ones far off.
#pragma once

#include <string>

namespace handd::load {

// Writes `path`: the objects of sim scenario `scenario` as it places them, then spheres on a
// grid 3 m and more from the origin, out of the hand's reach, up to `objects` in all. Throws
// std::runtime_error when it cannot be written.
void writeLargeScene(const std::string& path, const std::string& scenario, int objects);

} // namespace handd::load
