// The same scenario twice gives bit-identical physics: every recorded row and event equal.
#include <gtest/gtest.h>

#include <array>
#include <cstring>
#include <vector>

#include "core/arm_ik.hpp"
#include "physics_test_support.hpp"
#include "sim/world.hpp"
#include "support/nominal_grasp.hpp"

namespace valvesim {
namespace {

// A demanding scenario: at the valve, both pushes, a Gauss-Markov current, thruster noise.
Scenario Demanding() {
  Scenario s;
  StartAtNominalGrasp(&s, 1);
  for (ThrusterParams& t : s.vehicle.thrusters) t.noise_std_N = 1.0;
  s.current.model = "gauss_markov";
  s.current.stddev_m_s = Vec3(0.02, 0.02, 0.01);
  s.current.time_constant_s = 5.0;
  PushParams a;
  a.start_s = 1.5;
  a.duration_s = 0.5;
  a.force_N = Vec3(0, 30, 0);
  PushParams b;
  b.type = "impulse";
  b.start_s = 3.0;
  b.duration_s = 1.0;
  b.impulse_Ns = Vec3(-5, 0, 2);
  b.frame = "world";
  s.perturbations = {a, b};
  return s;
}

// One row of everything the physics produces.
std::vector<double> Row(const World& w) {
  std::vector<double> r;
  const VehicleState v = w.vehicle();
  for (int i = 0; i < 3; ++i) r.push_back(v.X_WB.translation()[i]);
  for (int i = 0; i < 9; ++i) r.push_back(v.X_WB.linear().data()[i]);
  for (int i = 0; i < 3; ++i) r.push_back(v.v_WB_W[i]);
  for (int i = 0; i < 3; ++i) r.push_back(v.w_WB_W[i]);
  for (int i = 0; i < 4; ++i) r.push_back(w.joint_angles()[i]);
  for (int i = 0; i < 4; ++i) r.push_back(w.joint_rates()[i]);
  for (int k = 0; k < w.num_valves(); ++k) r.push_back(w.valve_angle_rad(k));
  for (double f : w.thrusts_N()) r.push_back(f);
  for (int i = 0; i < 3; ++i) r.push_back(w.current_W()[i]);
  r.push_back(w.gripper().gap_m);
  r.push_back(w.contact_stats().max_impulse_Ns);
  return r;
}

struct Recording {
  std::vector<std::vector<double>> rows;
  std::vector<Event> events;
};

Recording Record(const Scenario& s) {
  World w(s);
  Recording rec;
  const std::array<double, 5> u = {0.2, -0.1, 0.3, 0.3, -0.2};
  for (int i = 0; i < 6000; ++i) {
    if (i == 1) w.CloseGripper();
    if (i == 1200) w.SetThrusterCommands(u);
    if (i == 1500) w.SetJointTargets(ArmJoints(w.joint_angles() + ArmJoints(0, 0, 0, 1.0)));
    if (i == 4000) w.OpenGripper();
    if (i == 4500) w.SetJointTargets(ArmJoints(0.3, 1.0, -0.6, 0.0));
    w.Step();
    if (i % 10 == 0) rec.rows.push_back(Row(w));
  }
  w.DrainEvents(&rec.events);
  return rec;
}

bool SameEvents(const std::vector<Event>& a, const std::vector<Event>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::memcmp(&a[i].t_s, &b[i].t_s, sizeof(double)) != 0 || a[i].type != b[i].type ||
        a[i].data != b[i].data) {
      return false;
    }
  }
  return true;
}

TEST(Determinism, SameScenarioTwiceGivesBitIdenticalRowsAndEvents) {
  const Scenario s = Demanding();
  const Recording a = Record(s);
  const Recording b = Record(s);
  ASSERT_EQ(a.rows.size(), b.rows.size());
  for (std::size_t i = 0; i < a.rows.size(); ++i) {
    ASSERT_EQ(a.rows[i].size(), b.rows[i].size());
    ASSERT_EQ(std::memcmp(a.rows[i].data(), b.rows[i].data(), a.rows[i].size() * sizeof(double)), 0)
        << "row " << i << " differs";
  }
  EXPECT_TRUE(SameEvents(a.events, b.events));
  // The run did exercise the grasp, the pushes and the current.
  EXPECT_FALSE(testing::EventsOfType(a.events, "grasp").empty());
  EXPECT_EQ(testing::EventsOfType(a.events, "perturbation_start").size(), 2u);
  EXPECT_FALSE(testing::EventsOfType(a.events, "current_start").empty());
  // A different seed changes the noise, hence the trajectory.
  Scenario other = s;
  other.seed = 7;
  const Recording c = Record(other);
  EXPECT_NE(a.rows.back(), c.rows.back());
}

}  // namespace
}  // namespace valvesim
