// The arm as links of the vehicle multibody: kinematic consistency, servo tracking, limits and
// the reaction of the free-floating vehicle.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/arm_kinematics.hpp"
#include "core/hydrodynamics.hpp"
#include "core/rng.hpp"
#include "physics_test_support.hpp"
#include "sim/world.hpp"

namespace valvesim {
namespace {

using testing::OpenWaterScenario;
using testing::RunFor;

void ExpectSamePose(const Pose3& a, const Pose3& b, double tol) {
  EXPECT_LT((a.translation() - b.translation()).norm(), tol);
  EXPECT_LT((a.linear() - b.linear()).norm(), tol);  // (acos loses precision near 0)
}

TEST(Arm, SimulatedToolPoseEqualsForwardKinematics) {
  Rng rng(5, "arm_test");
  for (int trial = 0; trial < 5; ++trial) {
    Scenario s = OpenWaterScenario();
    s.vehicle.initial_rpy_deg =
        Vec3(rng.Uniform(-20, 20), rng.Uniform(-20, 20), rng.Uniform(-180, 180));
    s.arm.slew.initial_rad = rng.Uniform(-0.4, 1.5);
    s.arm.elevation.initial_rad = rng.Uniform(-0.1, 1.4);
    s.arm.elbow.initial_rad = rng.Uniform(-1.2, 0.6);
    s.arm.roll.initial_rad = rng.Uniform(-3, 3);
    World w(s);
    ExpectSamePose(w.X_WE(), w.vehicle().X_WB * X_BE(s.arm, w.joint_angles()), 1e-12);
    w.SetJointTargets(ArmJoints(0.3, 0.7, -0.4, 2.0));
    RunFor(&w, 0.5, s.sim.physics_dt_s);  // moving, vehicle reacting
    ExpectSamePose(w.X_WE(), w.vehicle().X_WB * X_BE(s.arm, w.joint_angles()), 1e-9);
  }
}

TEST(Arm, JointsTrackPositionTargetsWithinTheSpeedLimit) {
  const Scenario s = OpenWaterScenario();
  World w(s);
  const ArmJoints target(0.2, 0.9, -0.5, 1.0);
  w.SetJointTargets(target);
  double max_rate = 0.0;
  const int n = 5000;
  for (int i = 0; i < n; ++i) {
    w.Step();
    max_rate = std::max(max_rate, w.joint_rates().cwiseAbs().maxCoeff());
  }
  const ArmJoints error(w.joint_angles() - target);
  std::printf(
      "[ measured ] joint tracking error after 5 s: %.2e %.2e %.2e %.2e deg, max rate %.4f rad/s\n",
      RadToDeg(error[0]), RadToDeg(error[1]), RadToDeg(error[2]), RadToDeg(error[3]), max_rate);
  for (int j = 0; j < 4; ++j) EXPECT_LT(std::abs(error[j]), DegToRad(0.5)) << "joint " << j;
  EXPECT_LE(max_rate, 0.73 * 1.001);  // within the solver's convergence
  EXPECT_GT(max_rate, 0.72);          // the large moves ran at the limit
}

TEST(Arm, VelocityTargetsMoveAtTheRateAndStopAtTheLimit) {
  const Scenario s = OpenWaterScenario();
  World w(s);
  w.SetJointVelocityTargets(ArmJoints(0.0, 0.2, 0.0, -0.5));
  RunFor(&w, 0.5, s.sim.physics_dt_s);
  EXPECT_NEAR(w.joint_rates()[1], 0.2, 1e-3);
  EXPECT_NEAR(w.joint_rates()[3], -0.5, 1e-3);
  RunFor(&w, 2.0, s.sim.physics_dt_s);  // elevation 1.25 + 0.2 * 2.5 would pass its 1.45 limit
  EXPECT_NEAR(w.joint_angles()[1], s.arm.elevation.max_rad, 2e-3);
  EXPECT_NEAR(w.joint_angles()[3], -0.5 * 2.5, 5e-3);  // the roll joint is continuous
  // Position targets beyond a limit are clamped to it.
  w.SetJointTargets(ArmJoints(3.0, 1.0, -0.3, 0.0));
  RunFor(&w, 3.0, s.sim.physics_dt_s);
  EXPECT_NEAR(w.joint_angles()[0], s.arm.slew.max_rad, 1e-3);
}

// With the hydrodynamic damping off, only internal forces act horizontally: moving the arm
// must leave the centre of mass in place, so the vehicle moves the other way by exactly what
// momentum predicts. The mass model here is core's (vehicle pose and joints), independent of
// Bullet's internals.
TEST(Arm, MovingTheArmMovesTheFreeVehicleAsMomentumPredicts) {
  Scenario s = OpenWaterScenario();
  s.vehicle.linear_damping.assign(6, 0.0);
  s.vehicle.quadratic_damping.assign(6, 0.0);
  World w(s);
  const BaseMassProperties mp = VehicleBaseMassProperties(s.vehicle, w.centre_of_gravity_B());
  auto com_W = [&](Vec3* arm_part) {
    const Pose3 X_WB = w.vehicle().X_WB;
    Vec3 sum = mp.mass_kg * (X_WB * mp.p_BoC_B_m);
    Vec3 arm = Vec3::Zero();
    double m = mp.mass_kg;
    for (const LinkLoad& l : ArmLinkLoads_B(s.vehicle, s.arm, w.joint_angles())) {
      arm += l.mass_kg * (X_WB * l.p_BoLcm_B);
      m += l.mass_kg;
    }
    if (arm_part) *arm_part = arm;
    return Vec3((sum + arm) / m);
  };
  Vec3 arm0;
  const Vec3 c0 = com_W(&arm0);
  const Vec3 p0 = w.vehicle().X_WB.translation();
  const double yaw0 = RpyFromRotation(w.vehicle().X_WB.linear()).z();
  // Swing the arm to port (slew 0.45 -> -0.2) and lower it (elevation 1.25 -> 0.6).
  w.SetJointTargets(ArmJoints(-0.2, 0.6, -0.3, 0.0));
  double max_com_shift = 0.0;
  for (int i = 0; i < 2000; ++i) {
    w.Step();
    max_com_shift = std::max(max_com_shift, (com_W(nullptr) - c0).norm());
  }
  Vec3 arm1;
  com_W(&arm1);
  const Vec3 dp = w.vehicle().X_WB.translation() - p0;
  const double dyaw = RpyFromRotation(w.vehicle().X_WB.linear()).z() - yaw0;
  std::printf(
      "[ measured ] arm swing: vehicle moved (%.4f, %.4f, %.4f) m, yawed %.4f rad; CoM shift %.2e "
      "m\n",
      dp.x(), dp.y(), dp.z(), dyaw, max_com_shift);
  EXPECT_LT(max_com_shift, 2e-5);
  EXPECT_GT(dp.norm(), 0.003);
  // The vehicle's displacement opposes the arm's first-moment change (sign and size).
  const Vec3 arm_shift = arm1 - arm0;  // kg m
  EXPECT_LT(dp.dot(arm_shift), 0.0);
  EXPECT_GT(dyaw, 0.005);  // swinging the arm to port (negative slew) yaws the vehicle to starboard
}

}  // namespace
}  // namespace valvesim
