// Intervention's grasp, retreat and turn phases (core/intervention.hpp; the state machine and
// the reach are in core/intervention.cpp).
#include <algorithm>
#include <cmath>

#include "core/intervention.hpp"
#include "core/intervention_internal.hpp"

namespace valvesim {
namespace intervention_internal {

double GraspAngleError(const Mat3& R_VE) {
  const Mat3 flip = Eigen::AngleAxisd(kPi, Vec3::UnitZ()).toRotationMatrix();
  return std::min(RotationAngle(R_VE), RotationAngle(flip.transpose() * R_VE));
}

}  // namespace intervention_internal

namespace {

using intervention_internal::GraspAngleError;

// Angle of the jaws (x_E) about z of the frame R_WR, rad in (-pi, pi].
double JawAngleAbout(const Mat3& R_WR, const Mat3& R_WE) {
  const Vec3 x_E_R = R_WR.transpose() * R_WE.col(0);
  return std::atan2(x_E_R.y(), x_E_R.x());
}

// Retreat: E backs off the cross-bar along -z_V to this distance before reaching again.
constexpr double kRetreatStandoff_m = 0.08;
constexpr double kRetreatReached_m = 0.01;
constexpr double kRetreatTimeout_s = 10.0;

// The turn ends once the valve, measured through the grasp, is this close to task.turn_deg
// (a fraction of the tolerance the task is judged by) for kTurnSettle_s.
constexpr double kTurnSettleFraction = 0.1;
constexpr double kTurnSettle_s = 0.25;

}  // namespace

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
  const double needed_s = reapproach_s + kRetreatTimeout_s + task_.grasp_settle_s +
                          2.0 * arm_.gripper.close_time_s + turn_s + kTurnSettle_s;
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
