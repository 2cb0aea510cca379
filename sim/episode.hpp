#pragma once
// What kind of episode a Simulation runs (sim/simulation.hpp).
#include "core/dmp.hpp"
#include "core/end_effector_controller.hpp"

namespace valvesim {

struct EpisodeSpec {
  enum class Mode { kPassive, kReproduce, kDemonstrate };
  Mode mode = Mode::kPassive;
  const DmpModel* model =
      nullptr;         // kReproduce: must outlive the Simulation's constructor (copied)
  int demo_index = 0;  // kDemonstrate: which demonstration (its pilot stream)
  // kReproduce, kDemonstrate: a controller of one's own in place of the hierarchical one
  // (core/end_effector_controller.hpp); null: the hierarchical controller. Must outlive the
  // Simulation.
  EndEffectorController* controller = nullptr;
};

}  // namespace valvesim
