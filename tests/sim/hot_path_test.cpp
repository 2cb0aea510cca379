// Once a run has started, a physics step allocates nothing on the heap (operator new is
// counted; Bullet's own arrays keep their capacity after the first steps).
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "allocation_counter.hpp"  // the hot paths allocate nothing
#include "core/arm_ik.hpp"
#include "physics_test_support.hpp"
#include "sim/world.hpp"
#include "support/nominal_grasp.hpp"

namespace valvesim {
namespace {

long AllocationsDuring(World* w, int steps) {
  g_allocations = 0;
  g_count_allocations = true;
  for (int i = 0; i < steps; ++i) w->Step();
  g_count_allocations = false;
  return g_allocations;
}

TEST(HotPath, SteppingAllocatesNothing) {
  Scenario s;  // at the valve, with a push and a Gauss-Markov current running
  StartAtNominalGrasp(&s, 1);
  s.current.model = "gauss_markov";
  s.current.stddev_m_s = Vec3(0.02, 0.02, 0.0);
  for (ThrusterParams& t : s.vehicle.thrusters) t.noise_std_N = 0.5;
  PushParams push;
  push.start_s = 2.0;
  push.duration_s = 30.0;
  push.force_N = Vec3(0, 5, 0);
  s.perturbations.push_back(push);
  World w(s);
  std::vector<Event> events;
  events.reserve(64);
  w.CloseGripper();
  testing::RunFor(&w, 2.5, s.sim.physics_dt_s);  // grasped, push started (events allocate)
  w.DrainEvents(&events);
  ASSERT_EQ(w.gripper().phase, GripperPhase::kGrasped);
  w.SetJointVelocityTargets(ArmJoints(0, 0, 0, 0.4));  // turning the valve
  testing::RunFor(&w, 0.5, s.sim.physics_dt_s);
  EXPECT_EQ(AllocationsDuring(&w, 2000), 0);
}

}  // namespace
}  // namespace valvesim
