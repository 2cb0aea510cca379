#include "core/teleop.hpp"

namespace valvesim {

void Teleop::Reset(const Pose3& X_WE_now) {
  X_WE_target_ = X_WE_now;
  approach_locked_ = false;
  turned_ = false;
}

void Teleop::ApplyJoystick(const JoystickIncrement& increment, const Pose3& X_WB) {
  const Mat3& R_WB = X_WB.linear();
  X_WE_target_.translation() += R_WB * increment.dp_B_m;
  Mat3 R_WE = X_WE_target_.linear();
  if (increment.droll_rad != 0.0) {
    R_WE = R_WE * Eigen::AngleAxisd(increment.droll_rad, Vec3::UnitZ()).toRotationMatrix();
  }
  if (increment.dyaw_rad != 0.0 || increment.dpitch_rad != 0.0) {
    const Mat3 R_B = (Eigen::AngleAxisd(increment.dyaw_rad, Vec3::UnitZ()) *
                      Eigen::AngleAxisd(increment.dpitch_rad, Vec3::UnitY()))
                         .toRotationMatrix();
    R_WE = R_WB * R_B * R_WB.transpose() * R_WE;
    approach_locked_ = true;
    turned_ = true;
  }
  // Re-orthonormalise: many small products drift.
  X_WE_target_.linear() = Eigen::Quaterniond(R_WE).normalized().toRotationMatrix();
}

DesiredEePose Teleop::Request(const Pose3& X_WB, const Pose3& X_WE_now) {
  if (!approach_locked_) {
    const Vec3 z_target = X_WE_target_.linear().col(2);
    const Vec3 z_now = X_WE_now.linear().col(2);
    const Mat3 R_turn = Eigen::Quaterniond::FromTwoVectors(z_target, z_now).toRotationMatrix();
    X_WE_target_.linear() = R_turn * X_WE_target_.linear();
  }
  DesiredEePose request;
  request.X_BE = X_WB.inverse() * X_WE_target_;
  request.align_approach = approach_locked_;
  request.align_now = turned_;
  turned_ = false;
  return request;
}

}  // namespace valvesim
