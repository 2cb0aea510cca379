// The keep-out (core/keep_out.hpp) and the controller's back_off level, in closed loop with the
// kinematic plant: the approach comes up to controller.keep_out_m from the panel face without
// crossing it, and a vehicle too close backs off before the arm swings.
#include "core/keep_out.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "controller_rig.hpp"

namespace valvesim {
namespace {

using controller_test::GraspPose_W;
using controller_test::Rig;

TEST(KeepOut, GeometryOfTheHullTheJawsAndTheFace) {
  const VehicleParams v;
  const std::vector<BodySphere> hull = HullEndSpheres_B(v);
  ASSERT_EQ(hull.size(), 6u);
  for (const BodySphere& s : hull) {
    EXPECT_DOUBLE_EQ(std::abs(s.centre_B_m.x()), v.hull_length_m / 2 - v.hull_radius_m);
    EXPECT_DOUBLE_EQ(s.radius_m, v.hull_radius_m);
  }
  // A face 2 m ahead of B, facing it: the hull's tips (x = 0.7 m) clear it by 1.3 m.
  const Pose3 X_BF =
      MakePose(Eigen::AngleAxisd(kPi / 2, Vec3::UnitY()).toRotationMatrix(), Vec3(2.0, 0.0, 0.0));
  ASSERT_NEAR((X_BF.linear().col(2) - Vec3::UnitX()).norm(), 0.0, 1e-12);  // z_F along x_B
  EXPECT_NEAR(HullFaceClearance_m(hull, X_BF), 2.0 - v.hull_length_m / 2, 1e-12);
  // The face is stem_length behind the cross-bar along z_V.
  const Pose3 X_WV = MakePose(Mat3::Identity(), Vec3(1.0, 2.0, 3.0));
  EXPECT_TRUE(FaceFromValve(X_WV, 0.11).translation().isApprox(Vec3(1.0, 2.0, 3.11)));
  // The arm at the ready pose: its nearest point is the farthest forward of its joints and
  // jaws, each less its size; moving the face 0.1 m away adds 0.1 m.
  const ArmParams arm;
  const double c = ArmFaceClearance_m(arm, X_BF, InitialJoints(arm));
  const Pose3 X_BF_far = MakePose(X_BF.linear(), Vec3(2.1, 0.0, 0.0));
  EXPECT_NEAR(ArmFaceClearance_m(arm, X_BF_far, InitialJoints(arm)), c + 0.1, 1e-12);
  EXPECT_LT(c, 2.0 - arm.mount_position_B_m.x());
}

Pose3 Translation_W(const Vec3& p_W) { return MakePose(Mat3::Identity(), p_W); }

// The face of the panel in W (the grasp pose's valve frame moved back by the stem).
Pose3 Face_W(const Rig& rig) { return FaceFromValve(GraspPose_W(rig), rig.panel.stem_length_m); }

// From 0.6 m farther back, the vehicle comes forward until the arm reaches the grasp. With the
// keep-out at 0.08 m (the jaws' tips clear the face by 0.105 m at the grasp) the approach
// slows down onto it and never crosses it; the grasp is still reached.
TEST(HierarchicalController, KeepOutHoldsTheApproachOffTheFace) {
  ControllerParams p;
  p.keep_out_m = 0.08;
  for (bool align : {false, true}) {
    Rig rig(p, Translation_W(Vec3(-0.6, 0.0, 0.0)));
    rig.X_WF = Face_W(rig);
    const Pose3 target = GraspPose_W(rig);
    rig.Run(target, align, 40.0);
    SCOPED_TRACE(::testing::Message() << "align " << align);
    EXPECT_LT(rig.EeError(target), 0.002);
    EXPECT_GE(*std::min_element(rig.clearance_m.begin(), rig.clearance_m.end()), 0.08 - 0.002);
    EXPECT_EQ(rig.ctrl.level(), ControlLevel::kArm);
  }
}

// A target that needs the arm nearer the face than the keep-out (0.15 m, the grasp needs
// ~0.12 m): the approach stops at the keep-out, short of the target, and stays there.
TEST(HierarchicalController, KeepOutIsNotCrossedForATargetBeyondIt) {
  for (double keep_out_m : {0.0, 0.15}) {
    ControllerParams p;
    p.keep_out_m = keep_out_m;
    Rig rig(p, Translation_W(Vec3(-0.6, 0.0, 0.0)));
    rig.X_WF = Face_W(rig);
    const Pose3 target = GraspPose_W(rig);
    rig.Run(target, true, 40.0);
    SCOPED_TRACE(::testing::Message() << "keep_out_m " << keep_out_m);
    const double least_m = *std::min_element(rig.clearance_m.begin(), rig.clearance_m.end());
    if (keep_out_m > 0.0) {
      EXPECT_GE(least_m, keep_out_m - 0.005);  // backing off starts 5 mm inside
      EXPECT_GT(rig.EeError(target), 0.01);
      // Settled, not cycling between backing off and reaching.
      int switches_late = 0;
      for (std::size_t k = rig.log.size() / 2; k < rig.log.size(); ++k) {
        switches_late += rig.log[k].switched ? 1 : 0;
      }
      EXPECT_LE(switches_late, 1);
    } else {  // the same run without the keep-out comes closer: the check above can fail
      EXPECT_LT(least_m, 0.15 - 0.02);
      EXPECT_LT(rig.EeError(target), 0.002);
    }
  }
}

// A vehicle that starts too close (the ready pose's jaws 1-2 cm from the face): it backs off
// first, and the clearance only grows until it exceeds the keep-out; then the arm reaches the
// grasp without crossing the keep-out again.
TEST(HierarchicalController, TooCloseTheVehicleBacksOffBeforeTheArmSwings) {
  ControllerParams p;
  p.keep_out_m = 0.08;
  double forward_m = 0.0;  // the vehicle moved toward the face until the jaws are that close
  for (;; forward_m += 0.005) {
    Rig probe(p, Translation_W(Vec3(forward_m, 0.0, 0.0)));
    probe.X_WF = Face_W(probe);
    if (probe.Clearance_m() < 0.02) break;
  }
  Rig rig(p, Translation_W(Vec3(forward_m, 0.0, 0.0)));
  rig.X_WF = Face_W(rig);
  ASSERT_GT(rig.Clearance_m(), 0.0);
  const Pose3 target = GraspPose_W(rig);
  const double start_m = rig.Clearance_m();
  rig.Run(target, true, 40.0);
  ASSERT_EQ(rig.log.front().level, ControlLevel::kBackOff);
  std::size_t k = 0;
  for (; k < rig.log.size() && rig.log[k].level == ControlLevel::kBackOff; ++k) {
    EXPECT_GE(rig.clearance_m[k], start_m - 1e-3) << "tick " << k;
  }
  ASSERT_LT(k, rig.log.size());
  for (; k < rig.log.size(); ++k) EXPECT_GE(rig.clearance_m[k], 0.08 - 0.005) << "tick " << k;
  EXPECT_LT(rig.EeError(target), 0.002);
}

// One tick at the hover with the grasp as the target, the keep-out 0.112 m: the grasp's
// configuration (jaws' tips 0.105 m off the face) would swing the arm nearer the face than the
// ready pose is (0.109 m), so the arm holds and the vehicle backs away.
TEST(HierarchicalController, AnArmSwingIntoTheKeepOutWaitsForTheVehicle) {
  ControllerParams p;
  p.keep_out_m = 0.112;
  Rig rig(p, Pose3::Identity());
  const Pose3 X_BF = rig.X_WB0.inverse() * Face_W(rig);
  const ArmJoints q = rig.plant.q();
  ASSERT_GT(ArmFaceClearance_m(rig.arm, X_BF, q), 0.107);
  DesiredEePose target{rig.X_WB0.inverse() * GraspPose_W(rig), true};
  target.X_BF = X_BF;
  const ControllerOutput out = rig.ctrl.Step(target, q, rig.X_WB0);
  EXPECT_EQ(out.level, ControlLevel::kBackOff);
  EXPECT_EQ(out.q_target, q);
  EXPECT_LT(out.face_clearance_m, 0.107);
  EXPECT_LT(out.nu_B.head<3>().dot(X_BF.linear().col(2)), -0.01);  // away from the face
  target.X_BF.reset();                                             // without the face the arm goes
  EXPECT_NE(rig.ctrl.Step(target, q, rig.X_WB0).q_target, q);
}

// Far from the face the keep-out changes nothing.
TEST(HierarchicalController, KeepOutFarFromTheFaceChangesNothing) {
  Rig with, without;
  with.X_WF = Face_W(with);
  Pose3 target = GraspPose_W(with);
  target.translation() += Vec3(-0.1, 0.1, -0.05);
  with.Run(target, true, 10.0);
  without.Run(target, true, 10.0);
  ASSERT_EQ(with.log.size(), without.log.size());
  for (std::size_t k = 0; k < with.log.size(); ++k) {
    ASSERT_EQ(with.log[k].q_target, without.log[k].q_target);
    ASSERT_EQ(with.log[k].nu_B, without.log[k].nu_B);
  }
}

}  // namespace
}  // namespace valvesim
