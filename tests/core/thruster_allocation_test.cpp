#include "core/thruster_allocation.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "core/rng.hpp"

namespace valvesim {
namespace {

TEST(ThrustLaw, QuadraticInTheCommandAndSaturating) {
  EXPECT_DOUBLE_EQ(ThrustFromCommand(0.5, 150.0), 37.5);
  EXPECT_DOUBLE_EQ(ThrustFromCommand(-0.5, 150.0), -37.5);
  EXPECT_DOUBLE_EQ(ThrustFromCommand(1.0, 150.0), 150.0);
  EXPECT_DOUBLE_EQ(ThrustFromCommand(3.0, 150.0), 150.0);  // commands clamp to [-1, 1]
  for (double f : {-150.0, -37.5, -1.0, 0.0, 2.0, 100.0, 150.0}) {
    EXPECT_NEAR(ThrustFromCommand(CommandForThrust(f, 150.0), 150.0), f, 1e-12);
  }
  EXPECT_DOUBLE_EQ(CommandForThrust(400.0, 150.0), 1.0);
}

TEST(Allocation, ConfigurationMatrixOfTheGirona500) {
  const auto T = ConfigurationMatrix(Girona500Thrusters());
  // Surge port at y = -0.2587 pushing +x: yaw moment N = x*dy - y*dx = +0.2587 N m per N.
  EXPECT_NEAR(T(0, 0), 1.0, 1e-15);
  EXPECT_NEAR(T(5, 0), 0.2587, 1e-15);
  EXPECT_NEAR(T(5, 1), -0.2587, 1e-15);
  // Heave bow at x = 0.5347 pushing +z (down): pitch moment M = z*dx - x*dz = -0.5347.
  EXPECT_NEAR(T(4, 2), -0.5347, 1e-15);
  // Sway at x = -0.0627 pushing +y: yaw N = -0.0627, roll K = y*dz - z*dy = +0.021.
  EXPECT_NEAR(T(5, 4), -0.0627, 1e-15);
  EXPECT_NEAR(T(3, 4), 0.021, 1e-15);
  EXPECT_EQ(ControlledRank(Girona500Thrusters()), 4);
}

TEST(Allocation, PseudoInverseRoundTripsTheControlledWrench) {
  const ThrusterAllocator a(Girona500Thrusters());
  Rng rng(3, "allocation_test");
  std::array<double, 5> f{};
  for (int i = 0; i < 200; ++i) {
    const Wrench4 tau(rng.Uniform(-100, 100), rng.Uniform(-60, 60), rng.Uniform(-100, 100),
                      rng.Uniform(-20, 20));
    const AllocationResult r = a.Allocate(tau, f);
    const Vec6 w = a.WrenchOf(f);
    if (!r.saturated) {
      EXPECT_NEAR((Wrench4(w[0], w[1], w[2], w[5]) - tau).norm(), 0.0, 1e-9) << tau.transpose();
    }
  }
  // Minimum norm: the two surge thrusters share a pure surge force equally.
  a.Allocate(Wrench4(100, 0, 0, 0), f);
  EXPECT_NEAR(f[0], 50.0, 1e-9);
  EXPECT_NEAR(f[1], 50.0, 1e-9);
  EXPECT_NEAR(std::abs(f[2]) + std::abs(f[3]) + std::abs(f[4]), 0.0, 1e-9);
}

TEST(Allocation, SaturationScalesTheWholeWrenchKeepingItsDirection) {
  const ThrusterAllocator a(Girona500Thrusters());
  std::array<double, 5> f{};
  const Wrench4 tau(600, 100, 200, 30);  // far beyond 2 x 150 N of surge
  const AllocationResult r = a.Allocate(tau, f);
  ASSERT_TRUE(r.saturated);
  double worst = 0.0;
  for (double fi : f) worst = std::max(worst, std::abs(fi));
  EXPECT_NEAR(worst, 150.0, 1e-9);  // the limiting thruster sits exactly at its limit
  const Vec6 w = a.WrenchOf(f);
  const Wrench4 got(w[0], w[1], w[2], w[5]);
  EXPECT_NEAR((got - r.scale * tau).norm(), 0.0, 1e-9);
  EXPECT_NEAR(got.normalized().dot(tau.normalized()), 1.0, 1e-12);
}

TEST(Allocation, CommandsReproduceTheThrusts) {
  const ThrusterAllocator a(Girona500Thrusters());
  std::array<double, 5> f{};
  std::array<double, 5> u{};
  const Wrench4 tau(80, -30, 40, 10);
  a.Allocate(tau, f);
  a.AllocateCommands(tau, u);
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(ThrustFromCommand(u[i], 150.0), f[i], 1e-9);
}

TEST(Allocation, DetectsALayoutThatCannotControlFourAxes) {
  std::vector<ThrusterParams> t = Girona500Thrusters();
  t.pop_back();  // no sway thruster
  EXPECT_EQ(ControlledRank(t), 3);
}

}  // namespace
}  // namespace valvesim
