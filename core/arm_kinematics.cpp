#include "core/arm_kinematics.hpp"

#include <cmath>

namespace valvesim {
namespace {

Pose3 Joint(const Vec3& offset, const Vec3& axis, double angle_rad) {
  return MakePose(Eigen::AngleAxisd(angle_rad, axis).toRotationMatrix(), offset);
}

}  // namespace

Pose3 X_BA(const ArmParams& arm) { return MakePose(Mat3::Identity(), arm.mount_position_B_m); }

std::array<Pose3, 5> ArmLinkPoses_A(const ArmParams& arm, const ArmJoints& q) {
  std::array<Pose3, 5> X;
  X[0] = Joint(Vec3::Zero(), Vec3::UnitZ(), q[0]);
  X[1] = X[0] * Joint(arm.elevation_offset_m, Vec3::UnitY(), q[1]);
  X[2] = X[1] * Joint(arm.elbow_offset_m, Vec3::UnitY(), q[2]);
  X[3] = X[2] * Joint(arm.roll_offset_m, Vec3::UnitZ(), q[3]);
  X[4] = X[3] * MakePose(Mat3::Identity(), arm.tool_offset_m);
  return X;
}

Pose3 X_AE(const ArmParams& arm, const ArmJoints& q) { return ArmLinkPoses_A(arm, q)[4]; }

Pose3 X_BE(const ArmParams& arm, const ArmJoints& q) { return X_BA(arm) * X_AE(arm, q); }

ArmJoints InitialJoints(const ArmParams& arm) {
  return {arm.slew.initial_rad, arm.elevation.initial_rad, arm.elbow.initial_rad,
          arm.roll.initial_rad};
}

Mat3 R_AE(const ArmJoints& q) {
  return (Eigen::AngleAxisd(q[0], Vec3::UnitZ()) * Eigen::AngleAxisd(q[1] + q[2], Vec3::UnitY()) *
          Eigen::AngleAxisd(q[3], Vec3::UnitZ()))
      .toRotationMatrix();
}

Vec3 ApproachAxis_A(const ArmJoints& q) {
  const double phi = q[1] + q[2];
  const double r = std::sin(phi);
  return {r * std::cos(q[0]), r * std::sin(q[0]), std::cos(phi)};
}

}  // namespace valvesim
