#include "core/hierarchical_controller.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <new>
#include <optional>
#include <stdexcept>
#include <vector>

#include "allocation_counter.hpp"  // the hot paths allocate nothing
#include "controller_rig.hpp"
#include "core/arm_ik.hpp"
#include "core/rng.hpp"
#include "core/teleop.hpp"

namespace valvesim {
namespace {

using controller_test::GraspPose_W;
using controller_test::kDt;
using controller_test::Rig;

TEST(HierarchicalController, ReachableTargetsAreReachedByTheArmAlone) {
  Rng rng(31, "controller/reachable");
  const ArmIk ik{ArmParams{}};
  for (int i = 0; i < 20; ++i) {
    Rig rig;
    ArmJoints q(rng.Uniform(-0.3, 1.4), rng.Uniform(0.0, 1.35), rng.Uniform(-1.1, 0.55),
                rng.Uniform(-3.0, 3.0));
    const Pose3 X_WE_target = rig.X_WB0 * X_BE(rig.arm, q);
    rig.Run(X_WE_target, /*align=*/true, 8.0);
    EXPECT_LT(rig.EeError(X_WE_target), 1e-9) << q.transpose();
    EXPECT_LT(RotationAngle(rig.plant.X_WE().linear().transpose() * X_WE_target.linear()), 1e-7);
    EXPECT_EQ(rig.Switches(), 0);
    EXPECT_EQ(rig.ctrl.level(), ControlLevel::kArm);
    EXPECT_LT((rig.plant.X_WB().translation() - rig.X_WB0.translation()).norm(), 1e-12);
    EXPECT_TRUE(rig.log.back().station_keeping);
  }
}

// The forward target: the grasp pose pushed 0.3 m (plus the margin left at the far edge)
// beyond the arm's reach along x_B.
TEST(HierarchicalController, TargetBeyondReachIsReachedByMovingTheVehicle) {
  for (bool align : {false, true}) {
    for (const Vec3& dir_B : {Vec3(1, 0, 0), Vec3(0, -1, 0), Vec3(0, 0, 1), Vec3(-1, 0, 0)}) {
      Rig rig;
      Pose3 X_WE_target = GraspPose_W(rig);
      const ArmIk& ik = rig.ctrl.ik();
      const Vec3 p0_A = X_WE_target.translation() - rig.X_WB0 * rig.arm.mount_position_B_m;
      double d = 0.0;
      while (
          (ik.ToolPosition_A(ik.ClosestFeasible(p0_A + d * dir_B, 0.0)) - p0_A - d * dir_B).norm() <
          0.3) {
        d += 0.001;
      }
      X_WE_target.translation() += rig.X_WB0.linear() * (d * dir_B);
      rig.Run(X_WE_target, align, 25.0);
      SCOPED_TRACE(::testing::Message() << "align " << align << " dir " << dir_B.transpose());
      EXPECT_LT(rig.EeError(X_WE_target), 0.01);
      EXPECT_EQ(rig.ctrl.level(), ControlLevel::kArm);
      EXPECT_EQ(rig.ctrl.ik_fallbacks(), 1);
      EXPECT_LE(rig.Switches(), 3);  // arm -> vehicle (-> align) -> arm, once
      // No oscillation: the vehicle moves one way along the direction, not much farther than
      // needed, and once E is within 1 cm of the target it stays there.
      const Vec3 dir_W = rig.X_WB0.linear() * dir_B;
      double along_prev = 0.0;
      double best_err = 1e9;
      bool arrived = false;
      for (std::size_t k = 0; k < rig.log.size(); ++k) {
        const double along = (rig.vehicle[k].translation() - rig.X_WB0.translation()).dot(dir_W);
        EXPECT_GT(along, along_prev - 1e-3) << "tick " << k;
        EXPECT_LT(along, rig.log[0].position_error_m + 0.05) << "tick " << k;
        along_prev = along;
        const double err = (rig.ee_W[k] - X_WE_target.translation()).norm();
        EXPECT_LT(err, best_err + 0.005) << "tick " << k;  // E never backs off (servo lag)
        best_err = std::min(best_err, err);
        if (arrived) {
          EXPECT_LT(err, 0.01) << "tick " << k;
        }
        arrived = arrived || err < 0.01;
      }
      EXPECT_TRUE(arrived);
      if (align) {
        EXPECT_LT(rig.log.back().approach_error_rad, DegToRad(rig.params.align_enter_deg));
      }
    }
  }
}

TEST(HierarchicalController, PushWhileHoldingIsCompensated) {
  const BodyVelocity pushes[] = {BodyVelocity(0, 0.25, 0, 0), BodyVelocity(-0.3, 0, 0, 0),
                                 BodyVelocity(0, 0, 0.2, 0), BodyVelocity(0, 0, 0, 0.15)};
  for (const BodyVelocity& push : pushes) {
    Rig rig;
    const Pose3 X_WE_target = GraspPose_W(rig);
    rig.Run(X_WE_target, true, 5.0);
    ASSERT_LT(rig.EeError(X_WE_target), 1e-9);
    rig.plant.Push(push);
    double worst = 0.0;
    for (int k = 0; k < 400; ++k) {
      rig.Tick(X_WE_target, true);
      worst = std::max(worst, rig.EeError(X_WE_target));
    }
    SCOPED_TRACE(::testing::Message() << "push " << push.transpose());
    EXPECT_GT(worst, 0.0);
    EXPECT_LT(rig.EeError(X_WE_target), 0.01);
    EXPECT_LT(RotationAngle(rig.plant.X_WE().linear().transpose() * X_WE_target.linear()),
              DegToRad(rig.params.align_enter_deg));
    EXPECT_EQ(rig.ctrl.level(), ControlLevel::kArm);
    RecordProperty("worst_ee_error_during_push_m", std::to_string(worst));
  }
}

TEST(HierarchicalController, SmallPushIsAbsorbedByTheArmAndTheHold) {
  Rig rig;
  const Pose3 X_WE_target = GraspPose_W(rig);
  rig.Run(X_WE_target, true, 2.0);
  rig.plant.Push(BodyVelocity(0, 0.03, 0, 0));
  double worst = 0.0;
  for (int k = 0; k < 300; ++k) {
    rig.Tick(X_WE_target, true);
    worst = std::max(worst, rig.EeError(X_WE_target));
  }
  EXPECT_EQ(rig.Switches(), 0);  // the arm alone keeps E on the target ...
  EXPECT_LT(worst, 0.02);        // ... up to its joint-speed lag
  // ... and the hold brings the vehicle back.
  EXPECT_LT((rig.plant.X_WB().translation() - rig.X_WB0.translation()).norm(), 0.002);
}

TEST(HierarchicalController, MisalignedApproachIsAlignedByTheVehicle) {
  for (const Vec3& axis : {Vec3(0, 0, 1), Vec3(0, 1, 0), Vec3(0, 1, 1).normalized()}) {
    Rig rig;
    Pose3 X_WE_target = GraspPose_W(rig);
    // Turn the target's orientation by 6 deg about an axis through E (B axes).
    X_WE_target.linear() =
        Eigen::AngleAxisd(DegToRad(6.0), axis).toRotationMatrix() * X_WE_target.linear();
    rig.Run(X_WE_target, true, 30.0);
    SCOPED_TRACE(::testing::Message() << "axis " << axis.transpose());
    EXPECT_LT(rig.EeError(X_WE_target), 1e-6);
    const Vec3 z_now = rig.plant.X_WE().linear().col(2);
    const Vec3 z_want = X_WE_target.linear().col(2);
    EXPECT_LT(std::acos(std::min(1.0, z_now.dot(z_want))), DegToRad(rig.params.align_exit_deg));
    EXPECT_EQ(rig.ctrl.level(), ControlLevel::kArm);
    EXPECT_EQ(rig.ctrl.ik_fallbacks(), 0);
    EXPECT_GT(rig.Switches(), 0);
    // The same target without alignment: the vehicle stays, the approach follows the arm.
    Rig free;
    free.Run(X_WE_target, false, 10.0);
    EXPECT_EQ(free.Switches(), 0);
    EXPECT_LT(free.EeError(X_WE_target), 1e-9);
  }
}

TEST(HierarchicalController, CommandsRespectTheVelocityLimits) {
  Rig rig;
  Pose3 X_WE_target = GraspPose_W(rig);
  X_WE_target.translation() += Vec3(2.0, -1.5, 1.0);
  X_WE_target.linear() =
      Eigen::AngleAxisd(0.8, Vec3::UnitZ()).toRotationMatrix() * X_WE_target.linear();
  rig.Run(X_WE_target, true, 40.0);
  double max_u = 0, max_v = 0, max_w = 0, max_r = 0;
  for (const auto& o : rig.log) {
    max_u = std::max(max_u, std::abs(o.nu_B[0]));
    max_v = std::max(max_v, std::abs(o.nu_B[1]));
    max_w = std::max(max_w, std::abs(o.nu_B[2]));
    max_r = std::max(max_r, std::abs(o.nu_B[3]));
  }
  EXPECT_LE(max_u, 0.5 + 1e-12);
  EXPECT_LE(max_v, 0.2 + 1e-12);
  EXPECT_LE(max_w, 0.5 + 1e-12);
  EXPECT_LE(max_r, 0.3 + 1e-12);
  EXPECT_NEAR(max_v, 0.2, 1e-9);  // the sway limit is the binding one here
  EXPECT_LT(rig.EeError(X_WE_target), 0.01);
}

TEST(HierarchicalController, EveryLevelSwitchIsFlagged) {
  Rig rig;
  Pose3 far = GraspPose_W(rig);
  far.translation() += Vec3(0.4, 0.0, 0.0);
  const Pose3 near = GraspPose_W(rig);
  for (int round = 0; round < 3; ++round) {
    rig.Run(far, false, 15.0);
    rig.Run(near, false, 15.0);
  }
  int fallbacks = 0;
  ControlLevel level = ControlLevel::kArm;
  for (const auto& o : rig.log) {
    EXPECT_EQ(o.previous_level, level);
    EXPECT_EQ(o.switched, o.level != level);
    EXPECT_EQ(o.ik_fallback, o.switched && o.level == ControlLevel::kVehicleReach);
    if (o.ik_fallback) {
      ++fallbacks;
      EXPECT_NE(o.ik_verdict, IkVerdict::kReachable);
    }
    EXPECT_EQ(o.station_keeping, o.level == ControlLevel::kArm);
    level = o.level;
  }
  EXPECT_EQ(fallbacks, rig.ctrl.ik_fallbacks());
  EXPECT_GE(fallbacks, 3);
}

TEST(HierarchicalController, IsDeterministic) {
  Rig a, b;
  Pose3 target = GraspPose_W(a);
  target.translation() += Vec3(0.35, 0.1, -0.05);
  a.Run(target, true, 10.0);
  b.Run(target, true, 10.0);
  ASSERT_EQ(a.log.size(), b.log.size());
  for (std::size_t k = 0; k < a.log.size(); ++k) {
    ASSERT_EQ(a.log[k].q_target, b.log[k].q_target);
    ASSERT_EQ(a.log[k].nu_B, b.log[k].nu_B);
  }
}

TEST(HierarchicalController, StepDoesNotAllocate) {
  Rig rig;
  Pose3 target = GraspPose_W(rig);
  target.translation() += Vec3(0.3, 0.0, 0.0);
  const DesiredEePose request{rig.X_WB0.inverse() * target, true};
  g_allocations = 0;
  g_count_allocations = true;
  const ControllerOutput out = rig.ctrl.Step(request, rig.plant.q(), rig.X_WB0);
  g_count_allocations = false;
  EXPECT_EQ(g_allocations, 0);
  EXPECT_EQ(out.level, ControlLevel::kVehicleReach);
}

TEST(HierarchicalController, InconsistentHysteresisIsRejected) {
  ControllerParams p;
  p.align_exit_deg = 3.0;
  p.align_enter_deg = 2.0;
  EXPECT_THROW(HierarchicalController(ArmParams{}, p), std::invalid_argument);
}

// --- Teleoperation ---------------------------------------------------------------------------

TEST(Teleop, IncrementsMoveTheHeldTargetInVehicleAxes) {
  const Pose3 X_WB =
      MakePose(Eigen::AngleAxisd(0.5, Vec3::UnitZ()).toRotationMatrix(), Vec3(1, 2, 3));
  const Pose3 X_WE = X_WB * X_BE(ArmParams{}, InitialJoints(ArmParams{}));
  Teleop teleop(X_WE);
  JoystickIncrement inc;
  inc.dp_B_m = Vec3(0.01, 0.0, 0.0);
  teleop.ApplyJoystick(inc, X_WB);
  const DesiredEePose r = teleop.Request(X_WB, X_WE);
  EXPECT_LT(
      (r.X_BE.translation() - (X_WB.inverse() * X_WE).translation() - Vec3(0.01, 0, 0)).norm(),
      1e-12);
  EXPECT_FALSE(r.align_approach);
  // The target stays in W when the vehicle moves.
  const Pose3 X_WB_moved = X_WB * MakePose(Mat3::Identity(), Vec3(0.2, 0, 0));
  const DesiredEePose r2 = teleop.Request(X_WB_moved, X_WE);
  EXPECT_LT(((X_WB_moved * r2.X_BE).translation() - (X_WB * r.X_BE).translation()).norm(), 1e-12);
}

TEST(Teleop, YawAndPitchLockTheApproachRollTurnsTheJaws) {
  const ArmParams arm;
  const Pose3 X_WB = Pose3::Identity();
  const ArmJoints q = NominalGraspJoints(0.0);
  const Pose3 X_WE = X_WB * X_BE(arm, q);
  Teleop teleop(X_WE);
  JoystickIncrement roll;
  roll.droll_rad = 0.1;
  teleop.ApplyJoystick(roll, X_WB);
  DesiredEePose r = teleop.Request(X_WB, X_WE);
  EXPECT_FALSE(r.align_approach);
  EXPECT_NEAR(ArmIk::RollFor(q, r.X_BE.linear(), q[3]) - q[3], 0.1, 1e-12);
  EXPECT_LT((r.X_BE.linear().col(2) - X_WE.linear().col(2)).norm(), 1e-12);
  JoystickIncrement yaw;
  yaw.dyaw_rad = 0.05;
  teleop.ApplyJoystick(yaw, X_WB);
  r = teleop.Request(X_WB, X_WE);
  EXPECT_TRUE(r.align_approach);
  // The approach (forward) turned 0.05 rad to starboard about z_B.
  EXPECT_LT((r.X_BE.linear().col(2) - Vec3(std::cos(0.05), std::sin(0.05), 0)).norm(), 1e-12);
}

TEST(Teleop, JoystickThroughTheControllerMovesTheEndEffector) {
  Rig rig;
  Teleop teleop(rig.plant.X_WE());
  const Vec3 p0_W = rig.plant.X_WE().translation();
  JoystickIncrement inc;
  inc.dp_B_m = Vec3(0.0, -0.002, -0.002);  // 4 cm/s up and to port
  for (int k = 0; k < 50; ++k) {
    teleop.ApplyJoystick(inc, rig.plant.X_WB());
    const DesiredEePose request = teleop.Request(rig.plant.X_WB(), rig.plant.X_WE());
    const ControllerOutput out = rig.ctrl.Step(request, rig.plant.q(), rig.plant.X_WB());
    rig.plant.Step(kDt, out.q_target, out.nu_B);
  }
  for (int k = 0; k < 40; ++k) {
    const DesiredEePose request = teleop.Request(rig.plant.X_WB(), rig.plant.X_WE());
    const ControllerOutput out = rig.ctrl.Step(request, rig.plant.q(), rig.plant.X_WB());
    rig.plant.Step(kDt, out.q_target, out.nu_B);
  }
  const Vec3 moved_B = rig.X_WB0.linear().transpose() * (rig.plant.X_WE().translation() - p0_W);
  EXPECT_LT((moved_B - Vec3(0.0, -0.1, -0.1)).norm(), 1e-6);
}

}  // namespace
}  // namespace valvesim
