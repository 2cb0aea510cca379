#pragma once
// The metrics stage (docs/architecture.md, "Metrics contract"): every running and final metric
// of a run and the one decision on how it ended. It consumes the step's record and the true
// state at t_n, once per step; nothing else writes the summary.
//
// Running, every step: physics steps and simulated time, the largest contact impulse, the
// vehicle's excursion from its start, the least clearance of arm and hull to the panel face, the
// target valve's angle at each grasp, camera frames and accepted detections, the DMP reach's
// (phase time, true p_VE) samples; at the log rate, the navigation position error.
// The verdict, checked in this order: a non-finite vehicle state (numerical_failure), a contact
// impulse above task.collision_impulse_Ns (collision), the intervention's end (its failure, a
// demonstration, or the valve's true turn since the grasp against task.turn_deg +-
// task.turn_tolerance_deg: turned / turn_failed), sim.duration_s (passive, or timeout).
#include <cstdint>
#include <optional>
#include <vector>

#include "core/dmp.hpp"
#include "core/keep_out.hpp"
#include "core/scenario.hpp"
#include "sim/episode.hpp"
#include "sim/run_summary.hpp"
#include "sim/step_record.hpp"
#include "sim/world.hpp"

namespace valvesim {

class Intervention;

class RunMetrics {
 public:
  /// The reproduced DMP (episode.model) is copied, for rms_to_demo_mean_m. The scenario must
  /// outlive the RunMetrics.
  RunMetrics(const Scenario& scenario, const EpisodeSpec& episode, const World& world);

  /// The metrics stage of one step: the running metrics from the record and the true state, then
  /// the verdict if the run ends here (the final metrics are then filled). row_due: a
  /// trajectory row is logged on this step. intervention: null in a passive episode.
  std::optional<RunVerdict> Update(const StepRecord& record, const World& world,
                                   const Intervention* intervention, bool row_due);

  const RunSummary& summary() const { return summary_; }

 private:
  void Observe(const StepRecord& record, const World& world, bool row_due);
  std::optional<RunVerdict> Decide(const StepRecord& record, const World& world,
                                   const Intervention* intervention) const;
  void Complete(const RunVerdict& verdict, const World& world, const Intervention* intervention);
  // Least true clearance of the arm's joints and the hull to the panel face, m.
  double FaceClearance_m(const World& world) const;
  /// The target valve's turn since the latest grasp of it (true angle), deg; empty before one.
  std::optional<double> ValveTurnedSinceGraspDeg(const World& world) const;

  const Scenario& scenario_;
  EpisodeSpec::Mode mode_;
  std::optional<DmpModel> model_;
  std::int64_t end_step_ = 0;
  std::vector<BodySphere> hull_B_;
  Vec3 p_WB_start_ = Vec3::Zero();
  RunSummary summary_;
  std::optional<double> valve_angle_at_grasp_rad_;  // the target valve's, at the latest grasp
  bool was_grasped_ = false;
  double nav_error_sq_sum_ = 0.0;
  std::int64_t nav_error_count_ = 0;
  std::vector<double> reach_tau_s_;  // phase time and true p_VE during the DMP reach
  std::vector<Vec3> reach_p_VE_V_m_;
};

}  // namespace valvesim
