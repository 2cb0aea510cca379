#include "core/arm_kinematics.hpp"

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

}  // namespace valvesim
