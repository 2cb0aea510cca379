#include "core/intervention.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace valvesim {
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

// Angle of the jaws (x_E) about z of the frame R_WR, rad in (-pi, pi].
double JawAngleAbout(const Mat3& R_WR, const Mat3& R_WE) {
  const Vec3 x_E_R = R_WR.transpose() * R_WE.col(0);
  return std::atan2(x_E_R.y(), x_E_R.x());
}

// Rotation angle from R_VE to the nearer of the two ideal grasps (R_VE = I or Rz(pi): the jaws
// are symmetric), rad.
double GraspAngleError(const Mat3& R_VE) {
  const Mat3 flip = Eigen::AngleAxisd(kPi, Vec3::UnitZ()).toRotationMatrix();
  return std::min(RotationAngle(R_VE), RotationAngle(flip.transpose() * R_VE));
}

// Searching for the panel, the arm keeps this much beyond controller.keep_out_m from its
// charted face (the controller's back-off hysteresis) before the vehicle turns.
constexpr double kSearchKeepOutMargin_m = 0.02;

// Retreat: E backs off the cross-bar along -z_V to this distance before reaching again.
constexpr double kRetreatStandoff_m = 0.08;
constexpr double kRetreatReached_m = 0.01;
constexpr double kRetreatTimeout_s = 10.0;

// The turn ends once the valve, measured through the grasp, is this close to task.turn_deg
// (a fraction of the tolerance the task is judged by) for kTurnSettle_s.
constexpr double kTurnSettleFraction = 0.1;
constexpr double kTurnSettle_s = 0.25;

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

void Intervention::StartGrasp(const InterventionInputs& in) {
  X_WB_hold_ = in.X_WB;
  hold_latched_ = true;
  // The pilot closes on the pose it saw and accepted, the arm's as it is: the teleop's target
  // runs ahead of the servos, and going on to it would move the jaws while they close.
  q_hold_ = mode_ == Mode::kDemonstrate ? in.q : cmd_.q_target;
  cmd_.q_target = q_hold_;
  cmd_.gripper = GripperCommand::kClose;
  grasp_offset_sum_m_ = Vec3::Zero();
  grasp_angle_sum_rad_ = 0.0;
  grasp_samples_ = 0;
  Enter(TaskPhase::kGrasp, in.t_s);
}

void Intervention::Grasp(const InterventionInputs& in) {
  // Keep servoing E onto the grasp pose (X_VE = I) while the jaws close: the vehicle keeps
  // moving a little, and freezing the joints would let E drift off the bar. Position only: an
  // approach re-alignment now would swing the arm to another configuration under the jaws.
  if (in.X_WV && mode_ == Mode::kReproduce) {
    StepController(in, {.X_BE = in.X_WB.inverse() * *in.X_WV, .align_approach = false});
    q_hold_ = cmd_.q_target;
  } else {
    cmd_.q_target = q_hold_;
    Hold(in);
  }
  if (in.X_WV) {  // the estimate over the closing, for the check once the jaws hold
    grasp_offset_sum_m_ += cmd_.X_VE.translation();
    grasp_angle_sum_rad_ += GraspAngleError(cmd_.X_VE.linear());
    ++grasp_samples_;
  }
  const double patience_s = arm_.gripper.close_time_s + 2.0;
  if (in.gripper == GripperState::kGrasped) {
    if (mode_ == Mode::kDemonstrate) {
      grasp_time_s_ = in.t_s;
      cmd_.gripper = GripperCommand::kOpen;  // the demonstration ends at the grasp
      Enter(TaskPhase::kRelease, in.t_s);
      return;
    }
    // A grasp that is to turn the valve: the jaws centred on the cross-bar, the roll axis on
    // the stem, as far as the estimate tells - averaged over the closing, since one tick's
    // estimate is a few millimetres noisy.
    const double n = std::max(1, grasp_samples_);
    const double off_m = (grasp_offset_sum_m_ / n).norm();
    const double off_rad = grasp_angle_sum_rad_ / n;
    if (grasp_samples_ > 0 && (off_m > task_.grasp_position_tolerance_m / 2.0 ||
                               off_rad > DegToRad(task_.grasp_angle_tolerance_deg) / 2.0)) {
      RetryOrFail(in, "", "");
      if (cmd_.phase == TaskPhase::kRetreat) return;
    }
    grasp_time_s_ = in.t_s;
    StartTurn(in);
    Enter(TaskPhase::kTurn, in.t_s);
  } else if (in.gripper == GripperState::kClosedEmpty) {
    RetryOrFail(in, "grasp_failed",
                in.grasp_failure.empty() ? "the jaws closed on nothing" : in.grasp_failure);
  } else if (in.t_s - phase_start_s_ > patience_s) {
    Fail("grasp_failed", "the gripper did not finish closing", in.t_s);
  }
}

void Intervention::RetryOrFail(const InterventionInputs& in, std::string outcome,
                               std::string reason) {
  // A re-approach plays the DMP's last part, from where the demonstrations were as far from
  // the grasp as the retreat goes: allow that, the retreat, the grasp and the turn.
  const double turn_s = std::abs(DegToRad(task_.turn_deg)) / task_.turn_rate_rad_s;
  const double reapproach_s =
      dmp_ ? dmp_->model().duration_s - PhaseAtDistance(dmp_->model(), kRetreatStandoff_m) : 0.0;
  const double needed_s = reapproach_s + kRetreatTimeout_s +
                          task_.grasp_settle_s + 2.0 * arm_.gripper.close_time_s + turn_s +
                          kTurnSettle_s;
  if (mode_ == Mode::kReproduce && retries_left_ > 0 &&
      in.t_s + needed_s < scenario_.sim.duration_s) {
    --retries_left_;
    cmd_.gripper = GripperCommand::kOpen;
    Enter(TaskPhase::kRetreat, in.t_s);
    return;
  }
  if (!outcome.empty()) Fail(std::move(outcome), std::move(reason), in.t_s);
}

void Intervention::Retreat(const InterventionInputs& in) {
  if (!in.X_WV) {
    cmd_.q_target = q_hold_;
    Hold(in);
    return;
  }
  const Pose3 X_VE_standoff = MakePose(Mat3::Identity(), Vec3(0.0, 0.0, -kRetreatStandoff_m));
  StepController(in,
                 {.X_BE = in.X_WB.inverse() * *in.X_WV * X_VE_standoff, .align_approach = false});
  const bool open = in.gripper == GripperState::kOpen;
  const bool away =
      (cmd_.X_VE.translation() - X_VE_standoff.translation()).norm() < kRetreatReached_m;
  if (!open || !(away || in.t_s - phase_start_s_ > kRetreatTimeout_s)) return;
  ee_controller_->Reset(in.X_WB);
  // The re-approach is the learned movement's end, from the phase at which the demonstrations
  // were as far from the grasp as E is now (replaying it whole would first take E back out to
  // where the demonstrations started).
  const Vec6 x_VE = Vec6FromPose(cmd_.X_VE, dmp_->model().start.tail<3>());
  const double from_goal_m = (x_VE.head<3>() - dmp_->model().goal.head<3>()).norm();
  dmp_->Reset(x_VE, Vec6::Zero(), PhaseAtDistance(dmp_->model(), from_goal_m));
  played_out_s_.reset();
  Enter(TaskPhase::kReach, in.t_s);
}

void Intervention::StartTurn(const InterventionInputs& in) {
  roll_command_rad_ = in.q[3];
  // The reference for the valve's angle: the valve frame as estimated at the grasp (its z is the
  // stem); the jaws turn with the valve from here on.
  R_WV_turn_ = X_WV_last_ ? Mat3(X_WV_last_->linear()) : Mat3(in.X_WB.linear());
  jaw_angle_rad_ = JawAngleAbout(R_WV_turn_, in.X_WB.linear() * X_BE(arm_, in.q).linear());
  turned_rad_ = 0.0;
  turn_settled_since_s_.reset();
}

void Intervention::Turn(const InterventionInputs& in, double dt_s) {
  Hold(in);
  if (in.gripper != GripperState::kGrasped) {
    Fail("grasp_lost", "the valve slipped out of the jaws while turning", in.t_s);
    return;
  }
  // The valve's turn so far: the jaws hold it, so it is the jaws' turn about the stem, from the
  // IMU orientation and the encoders (the vehicle rolls passively under the reaction torque).
  const double jaw = JawAngleAbout(R_WV_turn_, in.X_WB.linear() * X_BE(arm_, in.q).linear());
  turned_rad_ += WrapAngle(jaw - jaw_angle_rad_);
  jaw_angle_rad_ = jaw;
  cmd_.valve_turned_rad = turned_rad_;
  const double remaining = DegToRad(task_.turn_deg) - turned_rad_;
  // Closed on the valve: the wrist aims at where it is plus what the valve still lacks.
  const double step = task_.turn_rate_rad_s * dt_s;
  roll_command_rad_ += std::clamp(in.q[3] + remaining - roll_command_rad_, -step, step);
  cmd_.q_target = q_hold_;
  cmd_.q_target[3] = roll_command_rad_;
  if (std::abs(remaining) <= kTurnSettleFraction * DegToRad(task_.turn_tolerance_deg)) {
    if (!turn_settled_since_s_) turn_settled_since_s_ = in.t_s;
    if (in.t_s - *turn_settled_since_s_ >= kTurnSettle_s) {
      cmd_.gripper = GripperCommand::kOpen;
      Enter(TaskPhase::kRelease, in.t_s);
      return;
    }
  } else {
    turn_settled_since_s_.reset();
  }
  const double expected_s = std::abs(DegToRad(task_.turn_deg)) / task_.turn_rate_rad_s;
  if (in.t_s - phase_start_s_ > expected_s + 15.0) {
    Fail("turn_failed",
         "the valve did not turn by task.turn_deg within 15 s of the expected time (turned " +
             std::to_string(static_cast<int>(std::lround(RadToDeg(turned_rad_)))) +
             " deg: stuck, or more torque than the wrist gives)",
         in.t_s);
  }
}

void Intervention::Release(const InterventionInputs& in) {
  Hold(in);
  if (in.gripper == GripperState::kOpen) Enter(TaskPhase::kDone, in.t_s);
}

}  // namespace valvesim
