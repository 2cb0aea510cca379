#include "core/intervention.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/intervention_internal.hpp"

namespace valvesim {

using intervention_internal::GraspAngleError;

const char* TaskPhaseName(TaskPhase phase) {
  switch (phase) {
    case TaskPhase::kWaitForValve:
      return "wait_for_valve";
    case TaskPhase::kReach:
      return "reach";
    case TaskPhase::kGrasp:
      return "grasp";
    case TaskPhase::kTurn:
      return "turn";
    case TaskPhase::kRelease:
      return "release";
    case TaskPhase::kDone:
      return "done";
    case TaskPhase::kFailed:
      return "failed";
    case TaskPhase::kRetreat:
      return "retreat";
  }
  return "?";
}

namespace {

// Searching for the panel, the arm keeps this much beyond controller.keep_out_m from its
// charted face (the controller's back-off hysteresis) before the vehicle turns.
constexpr double kSearchKeepOutMargin_m = 0.02;

}  // namespace

Pose3 PoseFromVec6(const Vec6& x) {
  return MakePose(RotationFromRpy(Vec3(x.tail<3>())), x.head<3>());
}

Vec6 Vec6FromPose(const Pose3& X_VE, const Vec3& rpy_reference_rad) {
  Vec6 x;
  x.head<3>() = X_VE.translation();
  const Vec3 rpy = RpyFromRotation(X_VE.linear());
  for (int i = 0; i < 3; ++i) x[3 + i] = UnwrapNear(rpy[i], rpy_reference_rad[i]);
  return x;
}

Intervention::Intervention(const Scenario& scenario, Mode mode, EndEffectorController* controller)
    : scenario_(scenario),
      mode_(mode),
      task_(scenario.task),
      arm_(scenario.arm),
      controller_(scenario.arm, scenario.controller, HullEndSpheres_B(scenario.vehicle)),
      ee_controller_(controller ? controller : &controller_),
      station_keeping_(scenario.vehicle_control.station_keeping),
      retries_left_(scenario.task.grasp_retries) {
  cmd_.q_target = ArmJoints(arm_.slew.initial_rad, arm_.elevation.initial_rad,
                            arm_.elbow.initial_rad, arm_.roll.initial_rad);
}

Intervention::Intervention(const Scenario& scenario, const DmpModel& model,
                           EndEffectorController* controller)
    : Intervention(scenario, Mode::kReproduce, controller) {
  dmp_.emplace(model);
}

Intervention::Intervention(const Scenario& scenario, int demo_index,
                           EndEffectorController* controller)
    : Intervention(scenario, Mode::kDemonstrate, controller) {
  pilot_.emplace(scenario.pilot, scenario.seed, demo_index);
  const std::size_t ticks =
      static_cast<std::size_t>(std::ceil(scenario.sim.duration_s * scenario.sim.control_rate_hz)) +
      1;
  recording_.t_s.reserve(ticks);
  recording_.p_VE_V_m.reserve(ticks);
  recording_.rpy_VE_rad.reserve(ticks);
  recording_.source =
      "pilot " + std::to_string(demo_index) + " (seed " + std::to_string(scenario.seed) + ")";
}

void Intervention::Enter(TaskPhase phase, double t_s) {
  cmd_.phase = phase;
  cmd_.phase_changed = true;
  phase_start_s_ = t_s;
  settled_since_s_.reset();
}

void Intervention::Fail(std::string outcome, std::string reason, double t_s) {
  failure_outcome_ = std::move(outcome);
  failure_reason_ = std::move(reason);
  Enter(TaskPhase::kFailed, t_s);
}

const InterventionCommand& Intervention::Tick(const InterventionInputs& in, double dt_s,
                                              const PilotView& pilot_view) {
  pilot_view_ = pilot_view;
  cmd_.phase_changed = false;
  cmd_.has_controller = false;
  cmd_.has_desired = false;
  cmd_.gripper = GripperCommand::kNone;
  cmd_.reach_paused_changed = false;
  if (in.X_WV) {
    cmd_.X_VE = in.X_WV->inverse() * in.X_WB * X_BE(arm_, in.q);
    X_WV_last_ = in.X_WV;
  }
  switch (cmd_.phase) {
    case TaskPhase::kWaitForValve:
      WaitForValve(in);
      break;
    case TaskPhase::kReach:
      if (in.X_WV) {
        Reach(in, *in.X_WV, dt_s);
      } else {
        Hold(in);
      }
      break;
    case TaskPhase::kGrasp:
      Grasp(in);
      break;
    case TaskPhase::kTurn:
      Turn(in, dt_s);
      break;
    case TaskPhase::kRelease:
      Release(in);
      break;
    case TaskPhase::kRetreat:
      Retreat(in);
      break;
    case TaskPhase::kDone:
    case TaskPhase::kFailed:
      Hold(in);
      break;
  }
  return cmd_;
}

void Intervention::Hold(const InterventionInputs& in) {
  if (!hold_latched_) {
    X_WB_hold_ = in.X_WB;
    hold_latched_ = true;
  }
  const double yaw_hold = RpyFromRotation(X_WB_hold_.linear()).z();
  cmd_.nu_B = station_keeping_.Update(in.X_WB, X_WB_hold_.translation(), yaw_hold);
}

void Intervention::StepController(const InterventionInputs& in, DesiredEePose target) {
  // The panel face from the valve estimate: stem_length_m behind the cross-bar along z_V.
  if (X_WV_last_) {
    target.X_BF = FaceFromValve(in.X_WB.inverse() * *X_WV_last_, scenario_.panel.stem_length_m);
  }
  cmd_.controller = ee_controller_->Step(target, in.q, in.X_WB);
  cmd_.has_controller = true;
  cmd_.q_target = cmd_.controller.q_target;
  cmd_.nu_B = cmd_.controller.nu_B;
}

void Intervention::WaitForValve(const InterventionInputs& in) {
  if (!in.X_WV) {
    if (in.t_s - phase_start_s_ > task_.wait_for_valve_timeout_s) {
      Fail("lost_valve", "the panel was not detected within task.wait_for_valve_timeout_s", in.t_s);
    }
    // Search: keep station where the vehicle is, facing the panel's charted place. But first
    // the keep-out, against the charted face until the panel is seen: a start with the arm
    // already near (or beside and past) the face backs straight away from it, since a turn
    // would swing the arm into the panel.
    Hold(in);
    if (BackOffFromChartedFace(in)) return;
    const Vec3 to_panel_W = scenario_.panel.position_W_m - in.X_WB.translation();
    cmd_.nu_B = station_keeping_.Update(in.X_WB, X_WB_hold_.translation(),
                                        std::atan2(to_panel_W.y(), to_panel_W.x()));
    return;
  }
  ee_controller_->Reset(in.X_WB);
  if (mode_ == Mode::kReproduce) {
    dmp_->Reset(Vec6FromPose(cmd_.X_VE, dmp_->model().start.tail<3>()));
  } else {
    teleop_.emplace(in.X_WB * X_BE(arm_, in.q));
  }
  Enter(TaskPhase::kReach, in.t_s);
  Reach(in, *in.X_WV, 0.0);
}

bool Intervention::BackOffFromChartedFace(const InterventionInputs& in) {
  const ControllerParams& c = scenario_.controller;
  if (c.keep_out_m <= 0.0) return false;
  const Pose3 X_WF = MakePose(scenario_.panel.R_WP(), scenario_.panel.position_W_m);
  const Pose3 X_BF = in.X_WB.inverse() * X_WF;
  const double needed_m = c.keep_out_m + kSearchKeepOutMargin_m;
  const double short_m = needed_m - ArmFaceClearance_m(arm_, X_BF, in.q);
  if (short_m <= 0.0) return false;
  // Away along the face's normal (-z_F), as the controller's back-off; the hold moves along.
  const Vec3 v_B = -c.keep_out_gain_1_s * short_m * X_BF.linear().col(2);
  cmd_.nu_B = BodyVelocity::Zero();
  cmd_.nu_B.head<3>() = v_B * std::min(1.0, c.max_surge_m_s / std::max(v_B.norm(), 1e-12));
  hold_latched_ = false;  // station is kept where the back-off ends
  return true;
}

bool Intervention::ReachMayGoOn(const InterventionInputs& in) {
  const double limit_m = task_.reach_max_valve_std_m;
  const bool was_paused = reach_paused_;
  if (!reach_paused_ && limit_m > 0.0 && in.valve_relative_std_m > limit_m) {
    reach_paused_ = true;
    paused_since_s_ = in.t_s;
    hold_latched_ = false;  // hold where the vehicle is now
  } else if (reach_paused_ && in.valve_relative_std_m <= 0.5 * limit_m) {
    reach_paused_ = false;
  }
  cmd_.reach_paused = reach_paused_;
  cmd_.reach_paused_changed = reach_paused_ != was_paused;
  if (!reach_paused_) return true;
  Hold(in);  // the arm keeps its last targets
  if (in.t_s - paused_since_s_ > task_.wait_for_valve_timeout_s) {
    Fail("lost_valve",
         "the valve estimate stayed uncertain (its std relative to the vehicle above "
         "task.reach_max_valve_std_m / 2) for task.wait_for_valve_timeout_s: the panel was not "
         "seen again",
         in.t_s);
  }
  return false;
}

void Intervention::Reach(const InterventionInputs& in, const Pose3& X_WV, double dt_s) {
  if (!ReachMayGoOn(in)) return;
  if (mode_ == Mode::kReproduce) {
    ReachByDmp(in, X_WV, dt_s);
  } else {
    ReachByPilot(in, X_WV);
  }
}

void Intervention::ReachByDmp(const InterventionInputs& in, const Pose3& X_WV, double dt_s) {
  const Vec6 x_actual = Vec6FromPose(cmd_.X_VE, dmp_->state().x.tail<3>());
  const DmpStep& step = dt_s > 0.0 ? dmp_->Step(dt_s, &x_actual) : dmp_->state();
  cmd_.dmp_phase_s = step.s;
  cmd_.dmp_tau_s = step.tau_s;
  cmd_.X_VE_desired = PoseFromVec6(step.x);
  cmd_.has_desired = true;
  StepController(in,
                 {.X_BE = in.X_WB.inverse() * X_WV * cmd_.X_VE_desired, .align_approach = true});
  if (!step.finished) return;
  if (!played_out_s_) played_out_s_ = in.t_s;
  // Close once E has stayed within the trigger distance of the grasp point for grasp_settle_s;
  // after reach_timeout_s, close anyway and let the gripper's grasp test decide.
  if (cmd_.X_VE.translation().norm() < task_.grasp_trigger_distance_m &&
      GraspAngleError(cmd_.X_VE.linear()) < DegToRad(task_.grasp_trigger_angle_deg)) {
    if (!settled_since_s_) settled_since_s_ = in.t_s;
  } else {
    settled_since_s_.reset();
  }
  const bool settled = settled_since_s_ && in.t_s - *settled_since_s_ >= task_.grasp_settle_s;
  if (settled || in.t_s - *played_out_s_ > task_.reach_timeout_s) StartGrasp(in);
}

void Intervention::ReachByPilot(const InterventionInputs& in, const Pose3& X_WV) {
  const Mat3 R_BV = in.X_WB.linear().transpose() * X_WV.linear();
  const JoystickIncrement increment =
      pilot_->Step(in.t_s, pilot_view_.X_VE_seen.value_or(cmd_.X_VE), R_BV);
  teleop_->ApplyJoystick(increment, in.X_WB);
  StepController(in, teleop_->Request(in.X_WB, in.X_WB * X_BE(arm_, in.q)));
  const Vec3 reference =
      recording_.rpy_VE_rad.empty() ? Vec3::Zero() : recording_.rpy_VE_rad.back();
  const Vec6 x = Vec6FromPose(cmd_.X_VE, reference);
  recording_.t_s.push_back(in.t_s);
  recording_.p_VE_V_m.push_back(x.head<3>());
  recording_.rpy_VE_rad.push_back(x.tail<3>());
  if (!pilot_->done()) return;
  if (pilot_->succeeded()) {
    StartGrasp(in);
  } else {
    Fail("pilot_gave_up", "the pilot did not reach the grasp pose within pilot.timeout_s", in.t_s);
  }
}

}  // namespace valvesim
