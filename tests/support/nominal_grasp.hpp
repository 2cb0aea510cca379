#pragma once
// Scenarios several tests and benchmarks share: starting at the nominal grasp, the demanding
// configuration (arm stretched, E on the handle); and the hull pushed against a wall.
#include "core/arm_ik.hpp"
#include "core/scenario.hpp"

namespace valvesim {

/// Starts `s` at the nominal grasp of valve `valve_index` (cross-bar angle 0 unless given): the
/// vehicle at NominalHoverX_WB, the arm at NominalGraspJoints, roll + roll_offset_rad.
void StartAtNominalGrasp(Scenario* s, int valve_index, double valve_angle_rad = 0.0,
                         double roll_offset_rad = 0.0);

/// Makes the panel wall-sized (3 x 3 m) and pushes the vehicle into it with 120 N in W for an
/// hour: after about 8 s the hull and arm touch it every step.
void PushAgainstAWall(Scenario* s);

}  // namespace valvesim
