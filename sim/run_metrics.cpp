#include "sim/run_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "core/intervention.hpp"

namespace valvesim {

RunMetrics::RunMetrics(const Scenario& scenario, const EpisodeSpec& episode, const World& world)
    : scenario_(scenario),
      mode_(episode.mode),
      end_step_(std::llround(scenario.sim.duration_s / scenario.sim.physics_dt_s)),
      hull_B_(HullEndSpheres_B(scenario.vehicle)),
      p_WB_start_(world.vehicle().X_WB.translation()) {
  if (episode.mode == EpisodeSpec::Mode::kReproduce && episode.model) model_ = *episode.model;
  summary_.seed = scenario.seed;
  summary_.vehicle_excursion_m = 0.0;
  summary_.max_contact_impulse_Ns = 0.0;
  summary_.min_face_clearance_m = FaceClearance_m(world);
  if (mode_ == EpisodeSpec::Mode::kReproduce) {
    const std::size_t ticks =
        static_cast<std::size_t>(scenario.sim.duration_s * scenario.sim.control_rate_hz) + 1;
    reach_tau_s_.reserve(ticks);
    reach_p_VE_V_m_.reserve(ticks);
  }
}

std::optional<RunVerdict> RunMetrics::Update(const StepRecord& record, const World& world,
                                             const Intervention* intervention, bool row_due) {
  Observe(record, world, row_due);
  std::optional<RunVerdict> verdict = Decide(record, world, intervention);
  if (verdict) Complete(*verdict, world, intervention);
  return verdict;
}

void RunMetrics::Observe(const StepRecord& record, const World& world, bool row_due) {
  summary_.physics_steps = record.step;
  summary_.sim_time_s = record.t_s;
  summary_.max_contact_impulse_Ns = world.contact_stats().max_impulse_Ns;
  if (record.nav_model_fault) summary_.nav_model_fault_s = record.t_s;
  const int k = scenario_.task.valve_index;
  const bool grasped = world.gripper().phase == GripperPhase::kGrasped;
  if (grasped && !was_grasped_) valve_angle_at_grasp_rad_ = world.valve_angle_rad(k);
  was_grasped_ = grasped;
  const Vec3 p_WB = world.vehicle().X_WB.translation();
  const double excursion = (p_WB - p_WB_start_).norm();
  if (std::isfinite(excursion)) {
    summary_.vehicle_excursion_m = std::max(*summary_.vehicle_excursion_m, excursion);
  }
  const double clearance_m = FaceClearance_m(world);
  if (std::isfinite(clearance_m)) {
    summary_.min_face_clearance_m = std::min(*summary_.min_face_clearance_m, clearance_m);
  }
  if (record.camera) ++summary_.camera_frames;
  if (record.camera_update && record.detected) ++summary_.detections;
  if (row_due) {
    nav_error_sq_sum_ += (record.X_WB_est.translation() - p_WB).squaredNorm();
    ++nav_error_count_;
  }
  const InterventionCommand* cmd = record.command;
  if (record.task_ticked && cmd && mode_ == EpisodeSpec::Mode::kReproduce &&
      cmd->phase == TaskPhase::kReach && cmd->has_desired) {
    reach_tau_s_.push_back(cmd->dmp_tau_s);
    reach_p_VE_V_m_.push_back((world.X_WV(k).inverse() * world.X_WE()).translation());
  }
}

std::optional<RunVerdict> RunMetrics::Decide(const StepRecord& record, const World& world,
                                             const Intervention* intervention) const {
  if (!world.vehicle().X_WB.translation().allFinite()) {
    return RunVerdict{false, "numerical_failure", "the vehicle state became non-finite"};
  }
  if (world.contact_stats().max_impulse_Ns > scenario_.task.collision_impulse_Ns) {
    return RunVerdict{false, "collision", "a contact impulse exceeded task.collision_impulse_Ns"};
  }
  if (intervention && intervention->finished()) {
    if (intervention->phase() == TaskPhase::kFailed) {
      return RunVerdict{false, intervention->failure_outcome(), intervention->failure_reason()};
    }
    if (mode_ == EpisodeSpec::Mode::kDemonstrate) {
      return RunVerdict{true, "demonstrated",
                        "the pilot reached the grasp pose and the grasp held"};
    }
    const double turned_deg = ValveTurnedSinceGraspDeg(world).value_or(0.0);
    if (std::abs(turned_deg - scenario_.task.turn_deg) <= scenario_.task.turn_tolerance_deg) {
      return RunVerdict{true, "turned", "the valve was grasped and turned by task.turn_deg"};
    }
    char reason[160];
    std::snprintf(reason, sizeof reason,
                  "the valve was released %.1f deg from its angle at the grasp, outside "
                  "task.turn_deg +- task.turn_tolerance_deg",
                  turned_deg);
    return RunVerdict{false, "turn_failed", reason};
  }
  if (record.step >= end_step_) {
    if (mode_ == EpisodeSpec::Mode::kPassive) {
      return RunVerdict{true, "passive",
                        "a passive episode (no controller) ran for sim.duration_s"};
    }
    return RunVerdict{false, "timeout", "the run reached sim.duration_s before the task was done"};
  }
  return std::nullopt;
}

void RunMetrics::Complete(const RunVerdict& verdict, const World& world,
                          const Intervention* intervention) {
  summary_.success = verdict.success;
  summary_.outcome = verdict.outcome;
  summary_.reason = verdict.reason;
  if (nav_error_count_ > 0) {
    summary_.nav_position_rms_m =
        std::sqrt(nav_error_sq_sum_ / static_cast<double>(nav_error_count_));
  }
  if (summary_.camera_frames > 0) {
    summary_.detection_rate =
        static_cast<double>(summary_.detections) / static_cast<double>(summary_.camera_frames);
  }
  summary_.valve_turned_deg = ValveTurnedSinceGraspDeg(world);
  if (!intervention) return;
  summary_.ik_fallbacks = intervention->end_effector_controller().ik_fallbacks();
  if (intervention->grasp_time_s()) {
    summary_.time_to_grasp_s = *intervention->grasp_time_s();
    const GraspCheck& check = world.gripper().last_check;
    summary_.grasp_position_error_m = check.position_error_m;
    summary_.grasp_orientation_error_deg = check.angle_error_deg;
  }
  if (model_ && reach_tau_s_.size() >= 2) {
    summary_.rms_to_demo_mean_m = RmsToDemoMean(*model_, reach_tau_s_, reach_p_VE_V_m_);
  }
}

double RunMetrics::FaceClearance_m(const World& world) const {
  // The true face of the panel the task is on (all valves share it).
  const Pose3 X_WB = world.vehicle().X_WB;
  const Pose3 X_BF = X_WB.inverse() * FaceFromValve(world.X_WV(scenario_.task.valve_index),
                                                    scenario_.panel.stem_length_m);
  return std::min(ArmFaceClearance_m(scenario_.arm, X_BF, world.joint_angles()),
                  HullFaceClearance_m(hull_B_, X_BF));
}

std::optional<double> RunMetrics::ValveTurnedSinceGraspDeg(const World& world) const {
  if (!valve_angle_at_grasp_rad_) return std::nullopt;
  return RadToDeg(world.valve_angle_rad(scenario_.task.valve_index) - *valve_angle_at_grasp_rad_);
}

}  // namespace valvesim
