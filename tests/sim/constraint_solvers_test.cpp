// The warm-started constraint solver (sim/constraint_solvers.hpp). That the starting impulse
// reaches the bodies exactly once is checked by the physics tests it must keep passing (a valve
// below breakaway stays put, sim/valve_test.cpp; the hover does not drift,
// sim/vehicle_dynamics_test.cpp); here: what the warm start buys, and that it keeps the pose.
#include <gtest/gtest.h>

#include <algorithm>

#include "physics_test_support.hpp"
#include "sim/world.hpp"

namespace valvesim {
namespace {

using testing::OpenWaterScenario;
using testing::RunFor;

TEST(ConstraintSolver, AnArmHoldingItsPoseConvergesInOneIteration) {
  const Scenario s = OpenWaterScenario();
  World w(s);
  const ArmJoints q0 = w.joint_angles();
  RunFor(&w, 0.5, s.sim.physics_dt_s);
  int most = 0;
  for (int i = 0; i < 500; ++i) {
    w.Step();
    most = std::max(most, w.solver_iterations_last_step());
  }
  // Cold, the four servo rows ran all 30 iterations every step.
  EXPECT_EQ(most, 1);
  EXPECT_LT((w.joint_angles() - q0).cwiseAbs().maxCoeff(), 1e-4);
  EXPECT_LT(w.joint_rates().cwiseAbs().maxCoeff(), 1e-4);
}

}  // namespace
}  // namespace valvesim
