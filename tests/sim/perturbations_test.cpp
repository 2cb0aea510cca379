// Scheduled pushes and water currents: timing, frames, events, statistics.
#include "sim/perturbations.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "physics_test_support.hpp"
#include "sim/world.hpp"

namespace valvesim {
namespace {

using testing::EventField;
using testing::EventsOfType;
using testing::OpenWaterScenario;
using testing::RunFor;

Scenario Undamped() {
  Scenario s = OpenWaterScenario();
  s.vehicle.linear_damping.assign(6, 0.0);
  s.vehicle.quadratic_damping.assign(6, 0.0);
  return s;
}

TEST(Perturbations, ForcePushActsForItsDurationAndEmitsStartAndEnd) {
  Scenario s = Undamped();
  PushParams push;
  push.start_s = 1.0;
  push.duration_s = 0.5;
  push.force_N = Vec3(0.0, 40.0, -10.0);
  push.frame = "world";
  s.perturbations.push_back(push);
  World w(s);
  const Vec3 p0 = w.system_momentum_W();
  RunFor(&w, 2.0, s.sim.physics_dt_s);
  const Vec3 dp = w.system_momentum_W() - p0;
  EXPECT_LT((dp - push.force_N * push.duration_s).norm(), 1e-6 * push.force_N.norm());
  std::vector<Event> events;
  w.DrainEvents(&events);
  const auto start = EventsOfType(events, "perturbation_start");
  const auto end = EventsOfType(events, "perturbation_end");
  ASSERT_EQ(start.size(), 1u);
  ASSERT_EQ(end.size(), 1u);
  EXPECT_DOUBLE_EQ(start[0].t_s, 1.0);
  EXPECT_DOUBLE_EQ(end[0].t_s, 1.5);
  EXPECT_EQ(EventField<std::string>(start[0], "frame"), "world");
  EXPECT_EQ(EventField<double>(start[0], "force_N_y"), 40.0);
}

TEST(Perturbations, BodyFramePushTurnsWithTheVehicle) {
  Scenario s = Undamped();
  s.vehicle.initial_rpy_deg = Vec3(0.0, 0.0, 90.0);  // facing east
  PushParams push;
  push.type = "impulse";
  push.start_s = 0.2;
  push.impulse_Ns = Vec3(15.0, 0.0, 0.0);  // forward
  s.perturbations.push_back(push);
  World w(s);
  RunFor(&w, 0.5, s.sim.physics_dt_s);
  const Vec3 p = w.system_momentum_W();
  EXPECT_NEAR(p.y(), 15.0, 1e-4);  // east
  EXPECT_NEAR(p.x(), 0.0, 1e-4);
  std::vector<Event> events;
  w.DrainEvents(&events);
  const auto start = EventsOfType(events, "perturbation_start");
  const auto end = EventsOfType(events, "perturbation_end");
  ASSERT_EQ(start.size(), 1u);
  ASSERT_EQ(end.size(), 1u);
  EXPECT_EQ(EventField<std::string>(start[0], "kind"), "impulse");
  EXPECT_NEAR(end[0].t_s - start[0].t_s, s.sim.physics_dt_s, 1e-12);
}

TEST(Perturbations, CameraOcclusionCoversItsWindowWithStartAndEndEvents) {
  Scenario s = testing::OpenWaterScenario();
  s.camera_occlusions.push_back({.start_s = 0.2, .duration_s = 0.3});
  s.camera_occlusions.push_back({.start_s = 0.4, .duration_s = 0.3});  // overlapping
  Perturbations p(s);
  std::vector<Event> events;
  std::vector<std::int64_t> occluded;
  for (std::int64_t n = 0; n < 1000; ++n) {
    p.Update(n, Mat3::Identity(), &events);
    if (p.CameraOccludedAt(n)) occluded.push_back(n);
  }
  ASSERT_FALSE(occluded.empty());
  EXPECT_EQ(occluded.front(), 200);
  EXPECT_EQ(occluded.back(), 699);
  EXPECT_EQ(occluded.size(), 500u);  // the union of [200, 500) and [400, 700)
  const auto start = EventsOfType(events, "camera_occlusion_start");
  const auto end = EventsOfType(events, "camera_occlusion_end");
  ASSERT_EQ(start.size(), 2u);
  ASSERT_EQ(end.size(), 2u);
  EXPECT_DOUBLE_EQ(start[0].t_s, 0.2);
  EXPECT_DOUBLE_EQ(end[0].t_s, 0.5);
  EXPECT_NEAR(EventField<double>(start[1], "duration_s"), 0.3, 1e-12);
  EXPECT_EQ(EventField<std::int64_t>(end[1], "index"), 1);
}

TEST(Perturbations, ThrusterFailuresActFromTheirTimeOnAndMultiply) {
  Scenario s = testing::OpenWaterScenario();
  s.thruster_failures.push_back({.thruster = 4, .start_s = 0.1, .thrust_factor = 0.5});
  s.thruster_failures.push_back({.thruster = 4, .start_s = 0.3, .thrust_factor = 0.5});
  s.thruster_failures.push_back({.thruster = 0, .start_s = 0.2, .thrust_factor = 0.0});
  Perturbations p(s);
  std::vector<Event> events;
  std::vector<std::vector<double>> factors;
  for (std::int64_t n = 0; n < 400; ++n) {
    p.Update(n, Mat3::Identity(), &events);
    factors.emplace_back(p.thrust_factors().begin(), p.thrust_factors().end());
  }
  EXPECT_EQ(factors[99], std::vector<double>({1, 1, 1, 1, 1}));
  EXPECT_EQ(factors[100], std::vector<double>({1, 1, 1, 1, 0.5}));
  EXPECT_EQ(factors[250], std::vector<double>({0, 1, 1, 1, 0.5}));
  EXPECT_EQ(factors[399], std::vector<double>({0, 1, 1, 1, 0.25}));
  const auto failed = EventsOfType(events, "thruster_failure");
  ASSERT_EQ(failed.size(), 3u);
  EXPECT_DOUBLE_EQ(failed[1].t_s, 0.2);
  EXPECT_EQ(EventField<std::string>(failed[1], "name"), s.vehicle.thrusters[0].name);
  EXPECT_EQ(EventField<std::int64_t>(failed[1], "thruster"), 0);
  EXPECT_EQ(EventField<double>(failed[1], "thrust_factor"), 0.0);
}

TEST(Perturbations, ADeadSwayThrusterLeavesTheVehicleUnableToSway) {
  // Commanding sway: with the sway thruster dead, the vehicle barely moves sideways.
  Scenario s = testing::OpenWaterScenario();
  const auto sway_after = [](Scenario sc) {
    World w(sc);
    for (int i = 0; i < 3000; ++i) {
      w.RequestBodyWrench(Wrench4(0.0, 60.0, 0.0, 0.0));
      w.Step();
    }
    return w.vehicle().v_WB_B().y();
  };
  const double healthy = sway_after(s);
  s.thruster_failures.push_back({.thruster = 4, .start_s = 0.0, .thrust_factor = 0.0});
  const double dead = sway_after(s);
  std::printf(
      "[ measured ] sway speed after 3 s of a 60 N sway demand: %.3f m/s healthy, "
      "%.4f m/s with the sway thruster dead\n",
      healthy, dead);
  EXPECT_GT(healthy, 0.2);
  EXPECT_LT(std::abs(dead), 0.1 * healthy);
}

TEST(Perturbations, StepCurrentChangesAtItsTimeWithAnEvent) {
  Scenario s;
  s.current.model = "step";
  s.current.velocity_W_m_s = Vec3(0.1, 0.0, 0.0);
  s.current.step_time_s = 0.5;
  s.current.step_velocity_W_m_s = Vec3(0.0, -0.2, 0.0);
  Perturbations p(s);
  std::vector<Event> events;
  p.Update(0, Mat3::Identity(), &events);
  EXPECT_EQ(p.current_W(), s.current.velocity_W_m_s);
  p.Update(499, Mat3::Identity(), &events);
  EXPECT_EQ(p.current_W(), s.current.velocity_W_m_s);
  p.Update(500, Mat3::Identity(), &events);
  EXPECT_EQ(p.current_W(), s.current.step_velocity_W_m_s);
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[0].type, "current_start");
  EXPECT_EQ(events[1].type, "current_step");
  EXPECT_DOUBLE_EQ(events[1].t_s, 0.5);
}

TEST(Perturbations, GaussMarkovCurrentHasItsStdAndCorrelationTime) {
  Scenario s;
  s.current.model = "gauss_markov";
  s.current.velocity_W_m_s = Vec3(0.05, 0.0, 0.0);
  s.current.stddev_m_s = Vec3(0.1, 0.02, 0.0);
  s.current.time_constant_s = 0.1;
  Perturbations p(s);
  std::vector<Event> events;
  const int n = 500000;  // 500 s at 1 ms: ~2500 correlation times
  const int lag = 100;   // one correlation time
  std::vector<double> x(n);
  double sum = 0.0, sum2 = 0.0;
  for (int i = 0; i < n; ++i) {
    p.Update(i, Mat3::Identity(), &events);
    x[static_cast<std::size_t>(i)] = p.current_W().x();
    sum += x[static_cast<std::size_t>(i)];
    sum2 += x[static_cast<std::size_t>(i)] * x[static_cast<std::size_t>(i)];
    ASSERT_EQ(p.current_W().z(), 0.0);
  }
  const double mean = sum / n;
  const double var = sum2 / n - mean * mean;
  double cov = 0.0;
  for (int i = 0; i + lag < n; ++i) {
    cov += (x[static_cast<std::size_t>(i)] - mean) * (x[static_cast<std::size_t>(i + lag)] - mean);
  }
  cov /= (n - lag);
  std::printf(
      "[ measured ] Gauss-Markov current: mean %.4f, std %.4f (0.1), autocorrelation at T %.3f "
      "(%.3f)\n",
      mean, std::sqrt(var), cov / var, std::exp(-1.0));
  EXPECT_NEAR(mean, 0.05, 0.01);
  EXPECT_NEAR(std::sqrt(var), 0.1, 0.006);
  EXPECT_NEAR(cov / var, std::exp(-1.0), 0.05);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].type, "current_start");
}

TEST(Perturbations, CurrentStreamIsSeeded) {
  Scenario s;
  s.current.model = "gauss_markov";
  s.current.stddev_m_s = Vec3(0.1, 0.1, 0.1);
  Perturbations a(s), b(s);
  s.seed = 2;
  Perturbations c(s);
  std::vector<Event> events;
  bool differs = false;
  for (int i = 0; i < 1000; ++i) {
    a.Update(i, Mat3::Identity(), &events);
    b.Update(i, Mat3::Identity(), &events);
    c.Update(i, Mat3::Identity(), &events);
    ASSERT_EQ(a.current_W(), b.current_W());
    differs = differs || a.current_W() != c.current_W();
  }
  EXPECT_TRUE(differs);
}

}  // namespace
}  // namespace valvesim
