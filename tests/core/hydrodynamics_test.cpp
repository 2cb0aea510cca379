#include "core/hydrodynamics.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace valvesim {
namespace {

TEST(Hydrodynamics, DampingIsLinearPlusQuadraticAndOpposesMotion) {
  VehicleParams p;
  Vec6 nu;
  nu << 0.5, -0.2, 0.1, 0.3, -0.1, 0.2;
  const Vec6 tau = DampingWrench_B(p, nu);
  EXPECT_NEAR(tau[0], -148.0 * 0.25, 1e-12);
  EXPECT_NEAR(tau[1], 148.0 * 0.04, 1e-12);
  EXPECT_NEAR(tau[3], -(130.0 + 180.0 * 0.3) * 0.3, 1e-12);
  EXPECT_NEAR(tau[5], -(130.0 + 180.0 * 0.2) * 0.2, 1e-12);
  for (int i = 0; i < 6; ++i) EXPECT_LE(tau[i] * nu[i], 0.0);
}

TEST(Hydrodynamics, RestoringMomentRightsARolledVehicle) {
  const Mat3 R = RotationFromRpy(0.1, 0.0, 0.0);
  const Vec3 m = RestoringMoment_B(R, Vec3(0, 0, 0.05), 1000.0);
  EXPECT_NEAR(m.x(), -1000.0 * 0.05 * std::sin(0.1), 1e-9);  // rolls back
}

TEST(Hydrodynamics, LagFactorIsTheExactFirstOrderStep) {
  const double dt = 0.001;
  const double tau = 0.2;
  double x = 0.0;
  for (int i = 0; i < 200; ++i) x += (1.0 - x) * LagFactor(dt, tau);
  EXPECT_NEAR(x, 1.0 - std::exp(-1.0), 1e-12);
  EXPECT_EQ(LagFactor(dt, 0.0), 1.0);
}

TEST(Hydrodynamics, HullBuoyancyBalancesTheTotalWetWeight) {
  VehicleParams v;
  ArmParams arm;
  double wet = v.mass_kg * v.gravity_m_s2;
  for (const LinkLoad& l : ArmLinkLoads_B(v, arm, InitialJoints(arm))) wet += l.wet_weight_N;
  EXPECT_NEAR(HullBuoyancy_N(v, arm), wet, 1e-9);
  v.net_buoyancy_N = 5.0;
  EXPECT_NEAR(HullBuoyancy_N(v, arm), wet + 5.0, 1e-9);
}

TEST(Hydrodynamics, TrimPutsTheHydrostaticMomentToZero) {
  VehicleParams v;
  ArmParams arm;
  const Vec3 g = EffectiveCentreOfGravity_B(v, arm);
  EXPECT_EQ(g.z(), v.p_BoG_B_m.z());
  // Moment about the B origin of every vertical load, level vehicle: (y W, -x W).
  Vec3 moment = v.mass_kg * v.gravity_m_s2 * g;
  for (const LinkLoad& l : ArmLinkLoads_B(v, arm, InitialJoints(arm)))
    moment += l.wet_weight_N * l.p_BoLcm_B;
  EXPECT_NEAR(moment.x(), 0.0, 1e-9);
  EXPECT_NEAR(moment.y(), 0.0, 1e-9);
  EXPECT_LT(g.x(), 0.0);  // the arm hangs forward: ballast moves aft
  v.trim_for_arm = false;
  EXPECT_EQ(EffectiveCentreOfGravity_B(v, arm), v.p_BoG_B_m);
}

TEST(Hydrodynamics, ArmLinkCentresFollowTheKinematics) {
  VehicleParams v;
  ArmParams arm;
  const ArmJoints q(0.3, 0.8, -0.4, 1.0);
  const auto loads = ArmLinkLoads_B(v, arm, q);
  const auto X = ArmLinkPoses_A(arm, q);
  EXPECT_NEAR(
      (loads[1].p_BoLcm_B - (arm.mount_position_B_m + X[1] * arm.elevation.link_com_m)).norm(), 0.0,
      1e-12);
  EXPECT_NEAR(loads[1].wet_weight_N, 2.0 * 9.81 - 9.81, 1e-12);
}

TEST(Hydrodynamics, AddedMassIsAPointMassAtTheBuoyancyCentre) {
  VehicleParams v;  // 98 kg at G = (0, 0, 0.05), 49 kg added, inertia 8
  const BaseMassProperties mp = VehicleBaseMassProperties(v, v.p_BoG_B_m);
  EXPECT_DOUBLE_EQ(mp.mass_kg, 147.0);
  EXPECT_NEAR(mp.p_BoC_B_m.z(), 98.0 * 0.05 / 147.0, 1e-15);
  // Parallel axes: 98 kg at 0.05 - c and 49 kg at c from C about x and y; z unchanged.
  const double c = 98.0 * 0.05 / 147.0;
  const double extra = 98.0 * (0.05 - c) * (0.05 - c) + 49.0 * c * c;
  EXPECT_NEAR(mp.I_C_B_kgm2(0, 0), 8.0 + extra, 1e-12);
  EXPECT_NEAR(mp.I_C_B_kgm2(1, 1), 8.0 + extra, 1e-12);
  EXPECT_NEAR(mp.I_C_B_kgm2(2, 2), 8.0, 1e-12);
  EXPECT_NEAR(mp.I_C_B_kgm2(0, 2), 0.0, 1e-15);
  // A horizontal CG offset gives the product of inertia of the two point masses.
  const Vec3 g(-0.03, 0.0, 0.05);
  const BaseMassProperties off = VehicleBaseMassProperties(v, g);
  const Vec3 dG = g - off.p_BoC_B_m;
  const Vec3 dA = -off.p_BoC_B_m;
  EXPECT_NEAR(off.I_C_B_kgm2(0, 2), -(98.0 * dG.x() * dG.z() + 49.0 * dA.x() * dA.z()), 1e-12);
}

}  // namespace
}  // namespace valvesim
