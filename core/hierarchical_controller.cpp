#include "core/hierarchical_controller.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace valvesim {
namespace {

double AngleBetween(const Vec3& a, const Vec3& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

}  // namespace

const char* ControlLevelName(ControlLevel level) {
  switch (level) {
    case ControlLevel::kArm:
      return "arm";
    case ControlLevel::kVehicleReach:
      return "vehicle_reach";
    case ControlLevel::kVehicleAlign:
      return "vehicle_align";
  }
  return "unknown";
}

double HeadingOf(const Pose3& X_WB) {
  const Mat3& R = X_WB.linear();
  return std::atan2(R(1, 0), R(0, 0));
}

struct HierarchicalController::Plan {
  IkSolutions exact;                   // IK with the exact limits
  bool reach_ok = false;               // the arm level may (keep or) take control
  ArmJoints q_ik = ArmJoints::Zero();  // chosen IK solution (when exact has one)
  Vec3 p_AE_A = Vec3::Zero();          // target position in A
  Mat3 R_AE = Mat3::Identity();        // target orientation in A
  double approach_error_rad = 0.0;     // of q_ik
  ControlLevel level = ControlLevel::kArm;
  ArmJoints q_target = ArmJoints::Zero();
};

HierarchicalController::HierarchicalController(const ArmParams& arm, const ControllerParams& params)
    : arm_(arm), params_(params), ik_(arm), X_BA_(X_BA(arm)) {
  if (params.align_exit_deg > params.align_enter_deg) {
    throw std::invalid_argument("controller.align_exit_deg must be <= align_enter_deg");
  }
  if (params.ik_enter_margin_rad > params.goal_margin_rad) {
    throw std::invalid_argument("controller.ik_enter_margin_rad must be <= goal_margin_rad");
  }
  Reset(Pose3::Identity());
}

void HierarchicalController::Reset(const Pose3& X_WB) {
  level_ = ControlLevel::kArm;
  X_WB_hold_ = X_WB;
  ik_fallbacks_ = 0;
  level_switches_ = 0;
}

void HierarchicalController::PlanArm(const DesiredEePose& target, const ArmJoints& q,
                                     Plan* plan) const {
  const Pose3 X_AE_target = X_BA_.inverse() * target.X_BE;
  plan->p_AE_A = X_AE_target.translation();
  plan->R_AE = X_AE_target.linear();
  const Vec3 z_desired = plan->R_AE.col(2);
  plan->exact = ik_.Solve(plan->p_AE_A, 0.0, q[0], q[3]);
  const bool from_vehicle = level_ == ControlLevel::kVehicleReach;
  plan->reach_ok =
      plan->exact.count > 0 &&
      (!from_vehicle || ik_.Solve(plan->p_AE_A, params_.ik_enter_margin_rad, q[0], q[3]).count > 0);
  if (plan->exact.count > 0) {
    plan->q_ik = plan->exact.q[ArmIk::ClosestIndex(plan->exact, q)];
    plan->approach_error_rad = AngleBetween(ApproachAxis_A(plan->q_ik), z_desired);
  }
  const double threshold_deg =
      level_ == ControlLevel::kArm ? params_.align_enter_deg : params_.align_exit_deg;
  const bool misaligned =
      target.align_approach && plan->approach_error_rad > DegToRad(threshold_deg);
  if (!plan->reach_ok) {
    plan->level = ControlLevel::kVehicleReach;
    plan->q_target =
        target.align_approach
            ? ik_.ApproachConfiguration(plan->p_AE_A, z_desired, params_.goal_margin_rad)
            : ik_.ClosestFeasible(plan->p_AE_A, params_.goal_margin_rad);
  } else {
    plan->level = misaligned ? ControlLevel::kVehicleAlign : ControlLevel::kArm;
    plan->q_target = plan->q_ik;
  }
  plan->q_target[3] = ArmIk::RollFor(plan->q_target, plan->R_AE, q[3]);
}

void HierarchicalController::PlanVehicle(const DesiredEePose& target, const Plan& plan,
                                         ControllerOutput* out) const {
  // The arm configuration the vehicle works toward: where it will put E (the vehicle brings
  // the target there) and, when aligning, the slew that realises the approach heading (the
  // vehicle turns until that slew is approach_slew_rad).
  ArmJoints goal = plan.q_target;
  double gain = params_.reach_gain_1_s;
  if (plan.level == ControlLevel::kVehicleAlign) {
    goal = ik_.ApproachConfiguration(plan.p_AE_A, plan.R_AE.col(2), params_.goal_margin_rad);
    gain = params_.align_gain_1_s;
  }
  BodyVelocity nu = BodyVelocity::Zero();
  // R_BA = I: a difference of positions in A is the same vector in B.
  nu.head<3>() = gain * (plan.p_AE_A - ik_.ToolPosition_A(goal));
  if (target.align_approach) {
    nu[3] = params_.yaw_gain_1_s * WrapAngle(goal[0] - params_.approach_slew_rad);
  }
  out->nu_B = Saturate(nu);
}

BodyVelocity HierarchicalController::HoldVelocity(const Pose3& X_WB) const {
  BodyVelocity nu;
  const Vec3 e_W = X_WB_hold_.translation() - X_WB.translation();
  nu.head<3>() = params_.hold_gain_1_s * (X_WB.linear().transpose() * e_W);
  nu[3] = params_.hold_yaw_gain_1_s * WrapAngle(HeadingOf(X_WB_hold_) - HeadingOf(X_WB));
  return Saturate(nu);
}

BodyVelocity HierarchicalController::Saturate(const BodyVelocity& nu) const {
  const double scale =
      std::max({1.0, std::abs(nu[0]) / params_.max_surge_m_s,
                std::abs(nu[1]) / params_.max_sway_m_s, std::abs(nu[2]) / params_.max_heave_m_s});
  BodyVelocity out = nu;
  out.head<3>() /= scale;
  out[3] = std::clamp(nu[3], -params_.max_yaw_rate_rad_s, params_.max_yaw_rate_rad_s);
  return out;
}

ControllerOutput HierarchicalController::Step(const DesiredEePose& target, const ArmJoints& q,
                                              const Pose3& X_WB) {
  Plan plan;
  PlanArm(target, q, &plan);
  ControllerOutput out;
  out.previous_level = level_;
  out.level = plan.level;
  out.switched = plan.level != level_;
  out.ik_fallback = out.switched && plan.level == ControlLevel::kVehicleReach;
  if (out.switched) ++level_switches_;
  if (out.ik_fallback) ++ik_fallbacks_;
  if (out.switched && plan.level == ControlLevel::kArm) X_WB_hold_ = X_WB;
  level_ = plan.level;

  out.q_target = plan.q_target;
  out.ik_verdict = plan.exact.verdict;
  out.ik_limiting_joint = plan.exact.limiting_joint;
  out.position_error_m = (ik_.ToolPosition_A(plan.q_target) - plan.p_AE_A).norm();
  out.approach_error_rad = AngleBetween(ApproachAxis_A(plan.q_target), plan.R_AE.col(2));
  out.station_keeping = plan.level == ControlLevel::kArm;
  if (out.station_keeping) {
    out.nu_B = HoldVelocity(X_WB);
  } else {
    PlanVehicle(target, plan, &out);
  }
  return out;
}

}  // namespace valvesim
