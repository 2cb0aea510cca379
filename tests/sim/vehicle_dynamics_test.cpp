// The vehicle's rigid-body and hydrodynamic behaviour against analytic results.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "core/hydrodynamics.hpp"
#include "physics_test_support.hpp"
#include "sim/world.hpp"

namespace valvesim {
namespace {

using testing::OpenWaterScenario;
using testing::RunFor;

// Hydrostatic "first moment" m = sum of (downward load * position in B): vehicle weight at G and
// the links' wet weights at their CoMs (hull buoyancy acts at the origin). With zero net force
// the loads are a pure couple, whose stiffness about a horizontal axis is m.z().
Vec3 HydrostaticFirstMoment_B(const World& w, const Scenario& s) {
  Vec3 m = s.vehicle.mass_kg * s.vehicle.gravity_m_s2 * w.centre_of_gravity_B();
  for (const LinkLoad& l : ArmLinkLoads_B(s.vehicle, s.arm, InitialJoints(s.arm)))
    m += l.wet_weight_N * l.p_BoLcm_B;
  return m;
}

// Inertia of the whole vehicle + arm about an axis (unit, B) through the system CoM.
double SystemInertia(const Scenario& s, const World& w, const Vec3& axis_B) {
  const BaseMassProperties mp = VehicleBaseMassProperties(s.vehicle, w.centre_of_gravity_B());
  const auto links = ArmLinkLoads_B(s.vehicle, s.arm, InitialJoints(s.arm));
  Vec3 com = mp.mass_kg * mp.p_BoC_B_m;
  double m = mp.mass_kg;
  for (const LinkLoad& l : links) {
    com += l.mass_kg * l.p_BoLcm_B;
    m += l.mass_kg;
  }
  com /= m;
  auto perp2 = [&](const Vec3& p) { return (p - com).cross(axis_B).squaredNorm(); };
  double I = axis_B.dot(mp.I_C_B_kgm2 * axis_B) + mp.mass_kg * perp2(mp.p_BoC_B_m);
  for (const LinkLoad& l : links) I += l.mass_kg * perp2(l.p_BoLcm_B);  // link own inertia ~1e-3
  return I;
}

// Slope of log|x| against t by least squares.
double LogSlope(const std::vector<double>& t, const std::vector<double>& x) {
  double st = 0, sy = 0, stt = 0, sty = 0;
  const double n = static_cast<double>(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    const double y = std::log(std::abs(x[i]));
    st += t[i];
    sy += y;
    stt += t[i] * t[i];
    sty += t[i] * y;
  }
  return (n * sty - st * sy) / (n * stt - st * st);
}

TEST(VehicleDynamics, NeutralVehicleHoversWithoutDrift) {
  const Scenario s = OpenWaterScenario();
  World w(s);
  EXPECT_NEAR(w.buoyancy_N(), w.weight_N(), 1e-9);
  const Pose3 X0 = w.vehicle().X_WB;
  RunFor(&w, 60.0, s.sim.physics_dt_s);
  const Pose3 X1 = w.vehicle().X_WB;
  std::printf("[ measured ] hover drift over 60 s: %.3g m\n",
              (X1.translation() - X0.translation()).norm());
  EXPECT_LT((X1.translation() - X0.translation()).norm(), 0.01);
  EXPECT_LT(RotationAngle(X0.linear().transpose() * X1.linear()), 1e-4);
}

// Roll or pitch offset decays with the slow root of I s^2 + D s + K, K = m.z() (the restoring
// stiffness, W z_G for the bare vehicle) and D the linear rotational damping.
void ExpectRestoringTimeConstant(int axis) {
  Scenario s = OpenWaterScenario();
  const double offset = 0.03;  // rad: small, so that the quadratic damping stays < 2 %
  s.vehicle.initial_rpy_deg[axis] = RadToDeg(offset);
  World w(s);
  const Vec3 axis_B = axis == 0 ? Vec3::UnitX() : Vec3::UnitY();
  const double K = HydrostaticFirstMoment_B(w, s).z();
  const double D = s.vehicle.linear_damping[static_cast<std::size_t>(3 + axis)];
  const double I = SystemInertia(s, w, axis_B);
  const double slow_root = (-D + std::sqrt(D * D - 4 * I * K)) / (2 * I);
  const double tau = -1.0 / slow_root;
  std::vector<double> t, angle;
  const double dt = s.sim.physics_dt_s;
  for (int i = 1; i <= 12000; ++i) {
    w.Step();
    if (i % 100 == 0 && i >= 3000) {
      t.push_back(i * dt);
      angle.push_back(RpyFromRotation(w.vehicle().X_WB.linear())[axis]);
    }
  }
  ASSERT_GT(angle.front(), 0.0);
  const double tau_measured = -1.0 / LogSlope(t, angle);
  std::printf(
      "[ measured ] %s decay: tau %.4f s, linearised model %.4f s (K %.2f N m/rad, I %.2f kg "
      "m^2)\n",
      axis == 0 ? "roll" : "pitch", tau_measured, tau, K, I);
  EXPECT_NEAR(tau_measured / tau, 1.0, 0.05) << "tau model " << tau << " s, measured "
                                             << tau_measured << " s (K " << K << ", I " << I << ")";
  // The restoring stiffness includes the arm: it differs from the bare W z_G.
  EXPECT_GT(std::abs(K - s.vehicle.mass_kg * s.vehicle.gravity_m_s2 * s.vehicle.p_BoG_B_m.z()),
            5.0);
}

TEST(VehicleDynamics, RollOffsetDecaysWithTheLinearisedTimeConstant) {
  ExpectRestoringTimeConstant(0);
}
TEST(VehicleDynamics, PitchOffsetDecaysWithTheLinearisedTimeConstant) {
  ExpectRestoringTimeConstant(1);
}

TEST(VehicleDynamics, UntrimmedVehicleSettlesWhereItsLoadsHangPlumb) {
  Scenario s = OpenWaterScenario();
  s.vehicle.trim_for_arm = false;
  World w(s);
  // Equilibrium: R m points straight down. With R = Ry(pitch) Rx(roll):
  const Vec3 m = HydrostaticFirstMoment_B(w, s);
  const double roll = std::atan2(m.y(), m.z());
  const double pitch = std::atan2(-m.x(), std::hypot(m.y(), m.z()));
  RunFor(&w, 40.0, s.sim.physics_dt_s);
  const Vec3 rpy = RpyFromRotation(w.vehicle().X_WB.linear());
  std::printf(
      "[ measured ] untrimmed equilibrium roll %.5f / pitch %.5f rad, predicted %.5f / %.5f\n",
      rpy.x(), rpy.y(), roll, pitch);
  EXPECT_NEAR(rpy.x(), roll, 2e-4);
  EXPECT_NEAR(rpy.y(), pitch, 2e-4);
  EXPECT_LT(pitch, -0.2);  // the arm pulls the nose down by a lot without trim
}

TEST(VehicleDynamics, SurgeForceReachesQuadraticTerminalVelocityWithAddedMassTimeConstant) {
  Scenario s = OpenWaterScenario();
  const double F = 50.0;
  PushParams push;
  push.start_s = 0.0;
  push.duration_s = 30.0;
  push.force_N = Vec3(F, 0, 0);
  push.frame = "body";
  s.perturbations.push_back(push);
  World w(s);
  const double M = w.inertial_mass_kg();
  EXPECT_NEAR(M, 98.0 + 49.0 + 6.0, 1e-9);
  // M u' = F - 148 u^2  =>  u = u_T tanh(t / tau), u_T = sqrt(F / 148), tau = M / sqrt(148 F).
  const double u_T = std::sqrt(F / 148.0);
  const double tau = M / std::sqrt(148.0 * F);
  const double dt = s.sim.physics_dt_s;
  const auto n_tau = static_cast<int>(std::llround(tau / dt));
  for (int i = 0; i < n_tau; ++i) w.Step();
  std::printf("[ measured ] surge u(tau = %.4f s) = %.5f m/s, model %.5f\n", tau,
              w.vehicle().v_WB_B().x(), u_T * std::tanh(1.0));
  EXPECT_NEAR(w.vehicle().v_WB_B().x() / (u_T * std::tanh(1.0)), 1.0, 0.02);
  for (int i = n_tau; i < 2 * n_tau; ++i) w.Step();
  EXPECT_NEAR(w.vehicle().v_WB_B().x() / (u_T * std::tanh(2.0)), 1.0, 0.02);
  RunFor(&w, 20.0, dt);
  std::printf("[ measured ] surge terminal %.5f m/s, sqrt(F/148) = %.5f m/s\n",
              w.vehicle().v_WB_B().x(), u_T);
  EXPECT_NEAR(w.vehicle().v_WB_B().x() / u_T, 1.0, 0.02);
  EXPECT_LT(std::abs(w.vehicle().v_WB_B().y()), 1e-3);
}

TEST(VehicleDynamics, ImpulseChangesTheVelocityByJOverTheInertialMass) {
  Scenario s = OpenWaterScenario();
  PushParams push;
  push.type = "impulse";
  push.start_s = 0.1;
  push.impulse_Ns = Vec3(30.0, -20.0, 10.0);
  push.frame = "world";
  s.perturbations.push_back(push);
  World w(s);
  RunFor(&w, 0.1, s.sim.physics_dt_s);
  const Vec3 p0 = w.system_momentum_W();
  w.Step();  // the impulse step
  const Vec3 dv = (w.system_momentum_W() - p0) / w.inertial_mass_kg();
  const Vec3 expected = push.impulse_Ns / w.inertial_mass_kg();  // m + m_added + arm links
  std::printf("[ measured ] impulse dv %.5f, J/M %.5f m/s (relative error %.2e)\n", dv.norm(),
              expected.norm(), (dv - expected).norm() / expected.norm());
  EXPECT_LT((dv - expected).norm(), 0.03 * expected.norm()) << dv.transpose();
  // The centre of mass moves at that velocity (momentum bookkeeping is consistent).
  const Vec3 c0 = w.system_com_W();
  w.Step();
  const Vec3 v_com = (w.system_com_W() - c0) / s.sim.physics_dt_s;
  EXPECT_LT((v_com - expected).norm(), 0.03 * expected.norm()) << v_com.transpose();
}

TEST(VehicleDynamics, ConstantCurrentCarriesTheVehicleThroughQuadraticDrag) {
  Scenario s = OpenWaterScenario();
  s.current.model = "constant";
  s.current.velocity_W_m_s = Vec3(0.0, 0.2, 0.0);
  World w(s);
  // Relative velocity r = v - c obeys M r' = -148 |r| r, r(0) = -c: v = c - c / (1 + 148 c t / M).
  const double c = 0.2;
  const double M = w.inertial_mass_kg();
  const double T = 20.0;
  RunFor(&w, T, s.sim.physics_dt_s);
  const double expected = c - c / (1.0 + 148.0 * c * T / M);
  std::printf("[ measured ] current drift v(20 s) = %.5f m/s, model %.5f\n", w.vehicle().v_WB_W.y(),
              expected);
  EXPECT_NEAR(w.vehicle().v_WB_W.y() / expected, 1.0, 0.03);
}

}  // namespace
}  // namespace valvesim
