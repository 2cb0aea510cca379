#include "core/hierarchical_controller.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

namespace valvesim {
namespace {

double AngleBetween(const Vec3& a, const Vec3& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

// Backing off starts when the clearance is this much short of keep_out_m (the approach itself
// only comes up to it: a push, the vehicle's drift or the estimate took it closer) and lasts
// until the clearance exceeds keep_out_m by kKeepOutHysteresis_m.
constexpr double kKeepOutTolerance_m = 0.005;
constexpr double kKeepOutHysteresis_m = 0.02;

}  // namespace

const char* ControlLevelName(ControlLevel level) {
  switch (level) {
    case ControlLevel::kArm:
      return "arm";
    case ControlLevel::kVehicleReach:
      return "vehicle_reach";
    case ControlLevel::kVehicleAlign:
      return "vehicle_align";
    case ControlLevel::kBackOff:
      return "back_off";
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
  double face_clearance_m = std::numeric_limits<double>::infinity();  // of q_target and the hull
  double back_off_m = 0.0;  // kBackOff: how far the clearance is short of what it must be
};

HierarchicalController::HierarchicalController(const ArmParams& arm, const ControllerParams& params,
                                               std::vector<BodySphere> hull_B)
    : arm_(arm), params_(params), ik_(arm), X_BA_(X_BA(arm)), hull_B_(std::move(hull_B)) {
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
  has_last_target_ = false;
  ik_fallbacks_ = 0;
  level_switches_ = 0;
}

ArmJoints HierarchicalController::FallbackConfiguration(const DesiredEePose& target,
                                                        const Plan& plan, double margin_rad) const {
  return target.align_approach
             ? ik_.ApproachConfiguration(plan.p_AE_A, plan.R_AE.col(2), margin_rad)
             : ik_.ClosestFeasible(plan.p_AE_A, margin_rad);
}

void HierarchicalController::PlanArm(const DesiredEePose& target, const ArmJoints& q,
                                     Plan* plan) const {
  const Pose3 X_AE_target = X_BA_.inverse() * target.X_BE;
  plan->p_AE_A = X_AE_target.translation();
  plan->R_AE = X_AE_target.linear();
  const Vec3 z_desired = plan->R_AE.col(2);
  plan->exact = ik_.Solve(plan->p_AE_A, 0.0, q[0], q[3]);
  if (plan->exact.count > 0) {
    plan->q_ik = plan->exact.q[ArmIk::ClosestIndex(plan->exact, q)];
    plan->approach_error_rad = AngleBetween(ApproachAxis_A(plan->q_ik), z_desired);
  }
  // Leaving the vehicle level takes margin to the limits and, when aligning, an IK solution
  // whose approach is about the one the arm holds already (else the arm would swing to the IK
  // configuration and back while the vehicle finishes the alignment).
  const bool from_vehicle = level_ == ControlLevel::kVehicleReach;
  plan->reach_ok =
      plan->exact.count > 0 &&
      (!from_vehicle ||
       (ik_.Solve(plan->p_AE_A, params_.ik_enter_margin_rad, q[0], q[3]).count > 0 &&
        (!target.align_approach || plan->approach_error_rad <= DegToRad(params_.align_enter_deg))));
  const double threshold_deg = level_ == ControlLevel::kArm && !target.align_now
                                   ? params_.align_enter_deg
                                   : params_.align_exit_deg;
  const bool misaligned =
      target.align_approach && plan->approach_error_rad > DegToRad(threshold_deg);
  if (!plan->reach_ok) {
    // The arm waits at the configuration nearest the target within the exact limits; the
    // vehicle works toward the same kind of configuration with goal_margin_rad to spare.
    plan->level = ControlLevel::kVehicleReach;
    plan->q_target = FallbackConfiguration(target, *plan, 0.0);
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
  const ArmJoints goal = FallbackConfiguration(target, plan, params_.goal_margin_rad);
  const double gain =
      plan.level == ControlLevel::kVehicleAlign ? params_.align_gain_1_s : params_.reach_gain_1_s;
  BodyVelocity nu = BodyVelocity::Zero();
  // R_BA = I: a difference of positions in A is the same vector in B.
  nu.head<3>() = gain * (plan.p_AE_A - ik_.ToolPosition_A(goal));
  if (target.align_approach) {
    // Turn about the vertical through the target, not about B's origin: the target then stays
    // put in B (the arm need not move) while its desired heading in B turns toward
    // approach_slew_rad. Turning about B's origin would first swing the achieved approach the
    // wrong way (the slew over-compensates the swing of the target).
    const double r = params_.yaw_gain_1_s * WrapAngle(goal[0] - params_.approach_slew_rad);
    const Vec3 p_BT_B = X_BA_ * plan.p_AE_A;
    nu.head<3>() += r * Vec3(p_BT_B.y(), -p_BT_B.x(), 0.0);  // -(r z) x p_BT_B
    nu[3] = r;
  }
  out->nu_B = Saturate(nu);
}

void HierarchicalController::KeepOut(const DesiredEePose& target, const ArmJoints& q,
                                     Plan* plan) const {
  if (!target.X_BF || params_.keep_out_m <= 0.0) return;
  const double hull = HullFaceClearance_m(hull_B_, *target.X_BF);
  // The arm's configuration for the target, and on the way there from where the arm is (the
  // joints' servos move about straight in joint space).
  double arm = std::numeric_limits<double>::infinity();
  for (const double f : {0.25, 0.5, 0.75, 1.0}) {
    arm = std::min(arm,
                   ArmFaceClearance_m(arm_, *target.X_BF, ArmJoints(q + f * (plan->q_target - q))));
  }
  plan->face_clearance_m = std::min(hull, arm);
  const double needed =
      params_.keep_out_m +
      (level_ == ControlLevel::kBackOff ? kKeepOutHysteresis_m : -kKeepOutTolerance_m);
  if (plan->face_clearance_m >= needed) return;
  plan->level = ControlLevel::kBackOff;
  plan->back_off_m = params_.keep_out_m + kKeepOutHysteresis_m - plan->face_clearance_m;
  // The vehicle backs off before the arm swings: the arm stays where it was commanded (or is).
  plan->q_target = has_last_target_ ? q_last_target_ : q;
}

BodyVelocity HierarchicalController::HoldVelocity(const Pose3& X_WB) const {
  BodyVelocity nu;
  const Vec3 e_W = X_WB_hold_.translation() - X_WB.translation();
  nu.head<3>() = params_.hold_gain_1_s * (X_WB.linear().transpose() * e_W);
  nu[3] = params_.hold_yaw_gain_1_s * WrapAngle(HeadingOf(X_WB_hold_) - HeadingOf(X_WB));
  return Saturate(nu);
}

BodyVelocity HierarchicalController::Saturate(const BodyVelocity& nu) const {
  // One factor for all four axes keeps the motion's direction (and a turn about the target
  // a turn about the target).
  const double scale = std::max(
      {1.0, std::abs(nu[0]) / params_.max_surge_m_s, std::abs(nu[1]) / params_.max_sway_m_s,
       std::abs(nu[2]) / params_.max_heave_m_s, std::abs(nu[3]) / params_.max_yaw_rate_rad_s});
  return BodyVelocity(nu / scale);
}

ControllerOutput HierarchicalController::Step(const DesiredEePose& target, const ArmJoints& q,
                                              const Pose3& X_WB) {
  Plan plan;
  PlanArm(target, q, &plan);
  KeepOut(target, q, &plan);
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
  q_last_target_ = plan.q_target;
  has_last_target_ = true;
  out.face_clearance_m = plan.face_clearance_m;
  out.ik_verdict = plan.exact.verdict;
  out.ik_limiting_joint = plan.exact.limiting_joint;
  out.position_error_m = (ik_.ToolPosition_A(plan.q_target) - plan.p_AE_A).norm();
  out.approach_error_rad = AngleBetween(ApproachAxis_A(plan.q_target), plan.R_AE.col(2));
  out.station_keeping = plan.level == ControlLevel::kArm;
  if (out.station_keeping) {
    out.nu_B = HoldVelocity(X_WB);
  } else if (plan.level == ControlLevel::kBackOff) {
    // Straight away from the face (-z_F), keep_out_gain_1_s per metre of clearance missing.
    BodyVelocity nu = BodyVelocity::Zero();
    nu.head<3>() = -params_.keep_out_gain_1_s * plan.back_off_m * target.X_BF->linear().col(2);
    out.nu_B = Saturate(nu);
  } else {
    PlanVehicle(target, plan, &out);
  }
  if (target.X_BF && params_.keep_out_m > 0.0 && plan.level != ControlLevel::kBackOff) {
    // Toward the face no faster than keep_out_gain_1_s times the clearance's margin over
    // keep_out_m: the vehicle comes up to the keep-out without crossing it.
    const Vec3 z_F_B = target.X_BF->linear().col(2);
    const double toward_m_s = out.nu_B.head<3>().dot(z_F_B);
    const double allowed_m_s =
        params_.keep_out_gain_1_s * std::max(0.0, plan.face_clearance_m - params_.keep_out_m);
    if (toward_m_s > allowed_m_s) out.nu_B.head<3>() -= (toward_m_s - allowed_m_s) * z_F_B;
  }
  return out;
}

}  // namespace valvesim
