#pragma once
// Checks of a scenario's initial state that only the physics can make: at t = 0 the robot
// (vehicle, arm links, jaws) must not touch the panel or a valve. A start in contact is a bad
// scenario (the first step would resolve the overlap with an arbitrary impulse), reported like
// any other validation problem rather than simulated as a collision.
#include <vector>

#include "core/scenario.hpp"

namespace valvesim {

/// One issue per touching pair (JSON pointer of the vehicle's initial pose), none when the
/// initial state is free of contact. Builds a World of its own; never throws for a scenario
/// that passed ValidateScenario.
std::vector<ScenarioIssue> InitialStateIssues(const Scenario& s);

}  // namespace valvesim
