#pragma once
// Scenarios that start at the nominal grasp: the demanding configuration (arm stretched, E on
// the handle) of several tests and benchmarks.
#include "core/arm_ik.hpp"
#include "core/scenario.hpp"

namespace valvesim {

/// Starts `s` at the nominal grasp of valve `valve_index` (cross-bar angle 0 unless given): the
/// vehicle at NominalHoverX_WB, the arm at NominalGraspJoints, roll + roll_offset_rad.
void StartAtNominalGrasp(Scenario* s, int valve_index, double valve_angle_rad = 0.0,
                         double roll_offset_rad = 0.0);

}  // namespace valvesim
