#pragma once
// The progress line of `valvesim run` on a terminal: simulated time against the episode's
// expected length, the task phase, and a wall-clock ETA. Display only: nothing here feeds a
// result (the clock is read by the caller).
#include <string>
#include <string_view>

#include "core/dmp.hpp"
#include "core/scenario.hpp"

namespace valvesim {

/// Two seconds for the gripper to close on the valve and to open again (gripper.close_s and
/// open_s are 0.5-1 s each, with the settle around them), s.
inline constexpr double kGraspAndReleaseAllowance_s = 2.0;

/// The simulated length an episode is expected to take, s, at most sim.duration_s: a
/// reproduction (model given) plays the DMP's duration T, settles task.grasp_settle_s, turns
/// |task.turn_deg| at task.turn_rate_rad_s and closes and releases the gripper
/// (kGraspAndReleaseAllowance_s); a passive episode (model null) runs sim.duration_s.
double ExpectedEpisodeSeconds(const Scenario& scenario, const DmpModel* model);

/// One progress line, without a newline, e.g.
///   "  t =   12.0 s of ~57.6 s  reach           ETA 0:04"
/// The ETA is the wall time the rest of the expected length takes at the pace so far
/// (wall_elapsed_s / t_s); past the expected length it is the bound to the time limit,
/// "ETA <= 1:10". "ETA -" before any simulated time has passed.
std::string ProgressLine(double t_s, double expected_s, double limit_s, std::string_view phase,
                         double wall_elapsed_s);

}  // namespace valvesim
