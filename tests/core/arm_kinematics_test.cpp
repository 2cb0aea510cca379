#include "core/arm_kinematics.hpp"

#include <gtest/gtest.h>

#include "core/arm_ik.hpp"
#include "core/rng.hpp"

namespace valvesim {
namespace {

ArmJoints RandomJoints(Rng& rng, const ArmParams& arm) {
  return {rng.Uniform(arm.slew.min_rad, arm.slew.max_rad),
          rng.Uniform(arm.elevation.min_rad, arm.elevation.max_rad),
          rng.Uniform(arm.elbow.min_rad, arm.elbow.max_rad), rng.Uniform(-kPi, kPi)};
}

TEST(ArmKinematics, ZeroConfigurationStacksTheOffsets) {
  const ArmParams arm;
  const auto X = ArmLinkPoses_A(arm, ArmJoints::Zero());
  for (const Pose3& X_AL : X) EXPECT_TRUE(X_AL.linear().isIdentity(1e-15));
  EXPECT_LT((X[0].translation() - Vec3::Zero()).norm(), 1e-15);
  EXPECT_LT((X[1].translation() - Vec3(0.1065, 0, 0)).norm(), 1e-15);
  EXPECT_LT((X[2].translation() - Vec3(0.1065 + 0.23332, 0, 0)).norm(), 1e-15);
  EXPECT_LT((X[3].translation() - Vec3(0.1065 + 0.23332 + 0.103, 0, 0.201)).norm(), 1e-15);
  EXPECT_LT((X[4].translation() - Vec3(0.44282, 0, 0.251)).norm(), 1e-12);
}

TEST(ArmKinematics, JointsTurnTheirLinksAboutTheDocumentedAxes) {
  const ArmParams arm;
  Rng rng(11, "arm_kinematics/axes");
  for (int i = 0; i < 200; ++i) {
    const ArmJoints q = RandomJoints(rng, arm);
    const auto X = ArmLinkPoses_A(arm, q);
    // Slew about z_A at A's origin; elevation, elbow about the y axes of L2, L3; roll about z_L4.
    EXPECT_LT((X[0].linear() * Vec3::UnitZ() - Vec3::UnitZ()).norm(), 1e-14);
    EXPECT_LT((X[1].linear().col(1) - X[0].linear().col(1)).norm(), 1e-14);
    EXPECT_LT((X[2].linear().col(1) - X[1].linear().col(1)).norm(), 1e-14);
    EXPECT_LT((X[3].linear().col(2) - X[2].linear().col(2)).norm(), 1e-14);
    // Joint pivots: L2 at elevation_offset_m in L1, and so on.
    EXPECT_LT((X[1].translation() - X[0] * arm.elevation_offset_m).norm(), 1e-14);
    EXPECT_LT((X[2].translation() - X[1] * arm.elbow_offset_m).norm(), 1e-14);
    EXPECT_LT((X[3].translation() - X[2] * arm.roll_offset_m).norm(), 1e-14);
    EXPECT_LT((X[4].translation() - X[3] * arm.tool_offset_m).norm(), 1e-14);
  }
}

TEST(ArmKinematics, ClosedFormsAgreeWithTheLinkChain) {
  const ArmParams arm;
  const ArmIk ik(arm);
  Rng rng(12, "arm_kinematics/closed_forms");
  for (int i = 0; i < 1000; ++i) {
    const ArmJoints q = RandomJoints(rng, arm);
    const Pose3 X = X_AE(arm, q);
    EXPECT_LT((ik.ToolPosition_A(q) - X.translation()).norm(), 1e-14);
    EXPECT_LT((R_AE(q) - X.linear()).norm(), 1e-14);
    EXPECT_LT((ApproachAxis_A(q) - X.linear().col(2)).norm(), 1e-14);
    EXPECT_LT((X_BE(arm, q).translation() - (arm.mount_position_B_m + X.translation())).norm(),
              1e-14);
  }
}

TEST(ArmKinematics, ToolPointsForwardWhenElevationPlusElbowIsHalfPi) {
  const ArmJoints q(0.0, 1.2, kPi / 2 - 1.2, 0.7);
  EXPECT_LT((ApproachAxis_A(q) - Vec3::UnitX()).norm(), 1e-15);
  // Positive elevation raises the arm (z down): the upper arm's x gains -z.
  const auto X = ArmLinkPoses_A(ArmParams{}, ArmJoints(0.0, 0.5, 0.0, 0.0));
  EXPECT_LT(X[1].linear().col(0).z(), 0.0);
}

TEST(ArmKinematics, TheRollDoesNotMoveTheToolPoint) {
  const ArmParams arm;
  Rng rng(13, "arm_kinematics/roll");
  for (int i = 0; i < 100; ++i) {
    ArmJoints q = RandomJoints(rng, arm);
    const Vec3 p = X_AE(arm, q).translation();
    q[3] += rng.Uniform(-3.0, 3.0);
    EXPECT_LT((X_AE(arm, q).translation() - p).norm(), 1e-14);
  }
}

TEST(ArmKinematics, InitialJointsAreTheReadyPoseWithinLimits) {
  const ArmParams arm;
  const ArmJoints q = InitialJoints(arm);
  EXPECT_EQ(q[0], arm.slew.initial_rad);
  EXPECT_EQ(q[3], arm.roll.initial_rad);
  EXPECT_TRUE(ArmIk(arm).WithinLimits(q, 0.05)) << q.transpose();
}

}  // namespace
}  // namespace valvesim
