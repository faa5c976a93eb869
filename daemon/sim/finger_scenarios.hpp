// The one-finger scenarios: the index pressing boxes.
#pragma once

#include <memory>

#include "daemon/sim/script.hpp"

namespace handd::sim {

std::unique_ptr<ScriptedScenario> pressRelease();
std::unique_ptr<ScriptedScenario> pressTwoBoxes();

} // namespace handd::sim
