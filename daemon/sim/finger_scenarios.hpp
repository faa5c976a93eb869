// The finger scripts: the index pressing boxes, and the pinch that rolls what it holds.
#pragma once

#include <memory>

#include "daemon/sim/pinch.hpp"
#include "daemon/sim/script.hpp"

namespace handd::sim {

std::unique_ptr<ScriptedScenario> pressRelease();
std::unique_ptr<ScriptedScenario> pressTwoBoxes();
// The pinch of Fig. 12/13 rolling what it holds, twice (roll-sphere, orient-cylinder).
std::unique_ptr<ScriptedScenario> pinchAndRoll(const Pinch& pinch);

} // namespace handd::sim
