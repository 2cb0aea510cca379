#include "sim/initial_state.hpp"

#include <cstdio>

#include "sim/world.hpp"

namespace valvesim {

std::vector<ScenarioIssue> InitialStateIssues(const Scenario& s) {
  World world(s);
  std::vector<ScenarioIssue> issues;
  for (const TouchingPair& p : world.TouchingPairs()) {
    char message[256];
    std::snprintf(message, sizeof message,
                  "the initial state is in contact: %s touches %s (overlap %.1f mm); start the "
                  "vehicle farther from the panel, or the arm in another pose (/arm/*/initial_rad)",
                  p.part.c_str(), p.with.c_str(), p.penetration_m * 1000.0);
    issues.push_back({"/vehicle/initial_position_W_m", message});
  }
  return issues;
}

}  // namespace valvesim
