#include "core/velocity_controller.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace valvesim {
namespace {

// One axis of the vehicle: M v' = tau - (d_lin + d_quad |v|) v, explicit Euler at 1 ms.
struct Axis {
  double M, lin, quad, v = 0.0;
  void Step(double tau, double dt) { v += dt * (tau - (lin + quad * std::abs(v)) * v) / M; }
};

TEST(VelocityController, PiReachesTheSetpointWithoutSteadyError) {
  VehicleParams vehicle;
  VelocityControllerParams p;
  p.damping_feedforward = false;  // the integral alone must remove the damping's offset
  VelocityController c(p, vehicle);
  Axis surge{153.0, 0.0, 148.0};
  Axis yaw{9.0, 130.0, 180.0};
  const double dt = 0.001;
  for (int i = 0; i < 30000; ++i) {
    const Wrench4 tau =
        c.Update(BodyVelocity(0.3, 0, 0, 0.2), BodyVelocity(surge.v, 0, 0, yaw.v), dt);
    surge.Step(tau[0], dt);
    yaw.Step(tau[3], dt);
  }
  EXPECT_NEAR(surge.v, 0.3, 1e-4);
  EXPECT_NEAR(yaw.v, 0.2, 1e-4);
  // The integral holds the damping at the setpoint: 148 * 0.3^2 = 13.32 N.
  EXPECT_NEAR(p.ki[0] * c.integral()[0], 148.0 * 0.09, 0.05);
}

TEST(VelocityController, FeedforwardMakesTheSteadyIntegralVanish) {
  VehicleParams vehicle;
  VelocityControllerParams p;
  VelocityController c(p, vehicle);
  Axis surge{153.0, 0.0, 148.0};
  for (int i = 0; i < 30000; ++i)
    surge.Step(c.Update(BodyVelocity(0.3, 0, 0, 0), BodyVelocity(surge.v, 0, 0, 0), 0.001)[0],
               0.001);
  EXPECT_NEAR(surge.v, 0.3, 1e-4);
  EXPECT_NEAR(c.integral()[0], 0.0, 1e-3);
}

TEST(VelocityController, OutputIsLimitedAndTheIntegralDoesNotWindUp) {
  VehicleParams vehicle;
  VelocityControllerParams p;
  p.damping_feedforward = false;
  VelocityController c(p, vehicle);
  // Hold the plant still for 20 s against a large setpoint: the output saturates.
  for (int i = 0; i < 20000; ++i) {
    const Wrench4 tau = c.Update(BodyVelocity(2.0, 0, 0, 0), BodyVelocity::Zero(), 0.001);
    EXPECT_LE(std::abs(tau[0]), p.max_wrench[0] + 1e-12);
  }
  // Conditional integration: the integral stayed where the output first saturated, far below
  // what 20 s of error would have accumulated (40 m).
  EXPECT_LT(std::abs(c.integral()[0]), 0.1);
  // Released at the setpoint, the output drops below the limit at once (no stored windup).
  const Wrench4 tau = c.Update(BodyVelocity(2.0, 0, 0, 0), BodyVelocity(2.0, 0, 0, 0), 0.001);
  EXPECT_LT(std::abs(tau[0]), 0.2 * p.max_wrench[0]);
}

TEST(StationKeeping, CommandsTowardTheTargetInBodyAxes) {
  StationKeepingParams p;
  StationKeepingController c(p);
  // Vehicle at the origin facing east (+y_W): a target 0.1 m north is to its port side.
  const Pose3 X_WB = MakePose(RotationFromRpy(0, 0, kPi / 2), Vec3::Zero());
  const Vec4 cmd = c.Update(X_WB, Vec3(0.1, 0, 0), kPi / 2 + 0.2);
  EXPECT_NEAR(cmd[0], 0.0, 1e-12);
  EXPECT_NEAR(cmd[1], -0.4 * 0.1, 1e-12);  // sway to port (negative v)
  EXPECT_NEAR(cmd[3], 0.5 * 0.2, 1e-12);
}

TEST(StationKeeping, LimitsScaleTheTranslationAsAWhole) {
  StationKeepingParams p;
  StationKeepingController c(p);
  const Vec4 cmd = c.Update(Pose3::Identity(), Vec3(10.0, 10.0, 0.0), 3.0);
  // Sway limit 0.2 binds: both axes scale by the same factor, direction kept.
  EXPECT_NEAR(cmd[1], 0.2, 1e-12);
  EXPECT_NEAR(cmd[0], 0.2, 1e-12);
  EXPECT_NEAR(cmd[3], 0.3, 1e-12);  // yaw clamped on its own
}

}  // namespace
}  // namespace valvesim
