// The known acceleration of model-aided navigation: the commanded force through the thrusters'
// lag, plus damping, over the inertial mass (the loads it does not know are the filter's
// disturbance state: ekf_slam_test.cpp).
#include "core/commanded_acceleration.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "core/scenario.hpp"

namespace valvesim {
namespace {

constexpr double kDt = 0.001;

struct Rig {
  Scenario s;
  CommandedAcceleration model{s.vehicle, s.arm};

  // Holds f_B for t_s with the vehicle at rest at orientation R_WB; returns the last output.
  Vec3 Hold(const Vec3& f_B, double t_s, const Mat3& R_WB = Mat3::Identity(),
            const Vec3& v_W = Vec3::Zero()) {
    Vec3 a = Vec3::Zero();
    for (long i = 0, n = std::lround(t_s / kDt); i < n; ++i) a = model.Step(kDt, f_B, R_WB, v_W);
    return a;
  }
};

TEST(CommandedAcceleration, InertialMassIsHullAddedMassAndArmLinks) {
  Rig r;
  double links_kg = 0.0;
  for (const JointParams* j : r.s.arm.joints()) links_kg += j->link_mass_kg;
  EXPECT_DOUBLE_EQ(r.model.mass_kg(),
                   r.s.vehicle.mass_kg + r.s.vehicle.added_mass_kg.x() + links_kg);
}

TEST(CommandedAcceleration, AForceStepActsThroughTheThrusterLagAndIsThenHeld) {
  Rig r;
  const double F = 20.0, m = r.model.mass_kg();
  const double tau = r.s.vehicle.thrusters.front().time_constant_s;
  // One lag constant in: (1 - 1/e) of the force (the thrusters' time constants are equal).
  const Vec3 a_tau = r.Hold(Vec3(F, 0, 0), tau);
  EXPECT_NEAR(a_tau.x(), F / m * (1.0 - std::exp(-1.0)), 1e-3 * F / m);
  EXPECT_NEAR(a_tau.y(), 0.0, 1e-12);
  EXPECT_NEAR(a_tau.z(), 0.0, 1e-12);
  // Held (the vehicle at rest: no damping), the whole force: a load that balances it is the
  // filter's to estimate, not the model's to assume.
  const Vec3 a_held = r.Hold(Vec3(F, 0, 0), 20.0 * tau);
  EXPECT_NEAR(a_held.x(), F / m, 1e-6 * F / m);
  // Its release is a lagged step back to zero.
  const Vec3 a_released = r.Hold(Vec3::Zero(), 3.0 * tau);
  EXPECT_NEAR(a_released.x(), F / m * std::exp(-3.0), 1e-3 * F / m);
}

TEST(CommandedAcceleration, TheForceIsRotatedIntoW) {
  Rig r;
  const Mat3 R_WB = Eigen::AngleAxisd(kPi / 2.0, Vec3::UnitZ()).toRotationMatrix();
  const Vec3 a = r.Hold(Vec3(10.0, 0, 0), 1.0, R_WB);
  EXPECT_NEAR(a.x(), 0.0, 1e-12);
  EXPECT_GT(a.y(), 0.5 * 10.0 / r.model.mass_kg());  // x_B points along y_W
}

TEST(CommandedAcceleration, DampingOpposesTheEstimatedVelocity) {
  Rig r;
  const Vec3 v_W(0.3, 0.0, 0.0);
  const Vec3 a = r.model.Step(kDt, Vec3::Zero(), Mat3::Identity(), v_W);
  const double drag_N =
      r.s.vehicle.quadratic_damping[0] * 0.3 * 0.3 + r.s.vehicle.linear_damping[0] * 0.3;
  EXPECT_NEAR(a.x(), -drag_N / r.model.mass_kg(), 1e-3 * drag_N / r.model.mass_kg());
}

}  // namespace
}  // namespace valvesim
