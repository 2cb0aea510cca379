// Thruster lag, noise and the allocation as seen by the simulated vehicle.
#include "sim/thrusters.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>

#include "physics_test_support.hpp"
#include "sim/world.hpp"

namespace valvesim {
namespace {

TEST(Thrusters, FirstOrderLagReaches63PercentAtTheTimeConstant) {
  VehicleParams v;
  const double dt = 0.001;
  Thrusters t(v, 1, dt);
  const std::array<double, 5> u = {1.0, -0.5, 0.0, 0.0, 0.0};
  t.SetCommands(u);
  const int n_tau = static_cast<int>(std::llround(v.thrusters[0].time_constant_s / dt));
  double before = 0.0;
  for (int i = 0; i < n_tau; ++i) {
    before = t.thrusts_N()[0];
    t.Step();
  }
  const double target = 150.0 * (1.0 - std::exp(-1.0));
  const double one_step = t.thrusts_N()[0] - before;
  std::printf("[ measured ] thrust at tau: %.4f N, 63.2 %% of 150 N = %.4f N (one step = %.3f N)\n",
              t.thrusts_N()[0], target, one_step);
  EXPECT_LT(std::abs(t.thrusts_N()[0] - target), one_step);
  EXPECT_NEAR(t.thrusts_N()[1] / (-37.5 * (1.0 - std::exp(-1.0))), 1.0, 1e-9);
  for (int i = 0; i < 5000; ++i) t.Step();
  EXPECT_NEAR(t.thrusts_N()[0], 150.0, 1e-6);  // saturates at max_thrust_N
}

TEST(Thrusters, SeededNoiseHasItsStandardDeviationAndRepeats) {
  VehicleParams v;
  for (ThrusterParams& p : v.thrusters) p.noise_std_N = 2.0;
  Thrusters a(v, 42, 0.001);
  Thrusters b(v, 42, 0.001);
  double sum = 0.0, sum2 = 0.0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    a.Step();
    b.Step();
    ASSERT_EQ(a.thrusts_N()[3], b.thrusts_N()[3]);
    sum += a.thrusts_N()[3];
    sum2 += a.thrusts_N()[3] * a.thrusts_N()[3];
  }
  const double mean = sum / n;
  const double sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 0.0, 0.1);
  EXPECT_NEAR(sd, 2.0, 0.06);
}

TEST(Thrusters, AFailedThrusterGivesItsFractionOfTheThrustNoiseIncluded) {
  VehicleParams v;
  for (ThrusterParams& p : v.thrusters) p.noise_std_N = 2.0;
  Thrusters healthy(v, 7, 0.001);
  Thrusters failed(v, 7, 0.001);
  const std::array<double, 5> u = {0.8, 0.8, -0.5, 0.5, 0.3};
  healthy.SetCommands(u);
  failed.SetCommands(u);
  const std::array<double, 5> factors = {1.0, 0.0, 0.5, 1.0, 0.25};
  failed.SetThrustFactors(factors);
  for (int i = 0; i < 2000; ++i) {
    healthy.Step();
    failed.Step();
    for (std::size_t k = 0; k < 5; ++k) {
      ASSERT_EQ(failed.thrusts_N()[k], factors[k] * healthy.thrusts_N()[k]) << k;
    }
  }
  EXPECT_EQ(failed.thrusts_N()[1], 0.0);
  EXPECT_GT(std::abs(failed.thrusts_N()[2]), 10.0);
  // Healed, it gives its whole thrust again at once: the lag state never saw the failure.
  const std::array<double, 5> ones = {1.0, 1.0, 1.0, 1.0, 1.0};
  failed.SetThrustFactors(ones);
  healthy.Step();
  failed.Step();
  EXPECT_EQ(failed.thrusts_N()[1], healthy.thrusts_N()[1]);
}

TEST(Thrusters, RequestedWrenchIsWhatActsOnTheVehicleOnceTheLagSettles) {
  const Scenario s = testing::OpenWaterScenario();
  World w(s);
  const Wrench4 tau(60.0, -25.0, 30.0, 8.0);
  const AllocationResult r = w.RequestBodyWrench(tau);
  ASSERT_FALSE(r.saturated);
  testing::RunFor(&w, 3.0, s.sim.physics_dt_s);  // 15 time constants
  const ThrusterAllocator alloc(s.vehicle.thrusters);
  const Vec6 acting = alloc.WrenchOf(w.thrusts_N());
  EXPECT_NEAR((Wrench4(acting[0], acting[1], acting[2], acting[5]) - tau).norm(), 0.0, 1e-4);
  // The vehicle moves the way it is pushed: forward, to port, down, yawing to starboard.
  const VehicleState v = w.vehicle();
  EXPECT_GT(v.v_WB_B().x(), 0.1);
  EXPECT_LT(v.v_WB_B().y(), -0.05);
  EXPECT_GT(v.v_WB_B().z(), 0.05);
  EXPECT_GT(v.w_WB_B().z(), 0.01);
}

}  // namespace
}  // namespace valvesim
