#pragma once
// The columns of trajectory.csv: one list, visited to build the header once and to fill every
// row, so names and values cannot drift apart. Units are in the names; angles in rad; NaN
// where a value does not exist yet (no landmark, no desired pose outside the reach).
//
//   t_s, task_phase (TaskPhase code), control_level (ControlLevel code), dmp_phase_s, detected
//   true vehicle pose and body velocity; estimated position, its std and the position NEES;
//   estimated panel landmark; std_p_BV_m, the RMS std of the target valve relative to the
//   vehicle (ValveEstimate::relative_position_std_m); true / desired / estimated pose of E in the
//   target valve frame; joints and their targets; jaw gap; true and estimated valve angle;
//   commanded body velocity; thrust of every thruster.
#include <span>
#include <string>
#include <vector>

namespace valvesim {

class Simulation;

/// Column names for the simulation's scenario (thruster names come from it).
std::vector<std::string> TrajectoryColumns(const Simulation& sim);
/// Fills `row` (size = TrajectoryColumns(sim).size()) with the values of now. No allocation.
void FillTrajectoryRow(const Simulation& sim, std::span<double> row);

}  // namespace valvesim
