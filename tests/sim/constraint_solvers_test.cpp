// The constraint solvers (sim/constraint_solvers.hpp). That an impulse reaches the bodies
// exactly once is checked by the physics tests both must pass (a valve below breakaway stays put,
// sim/valve_test.cpp; the hover does not drift, sim/vehicle_dynamics_test.cpp); here: what each
// buys.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <string>
#include <utility>

#include "core/arm_ik.hpp"
#include "physics_test_support.hpp"
#include "sim/world.hpp"
#include "support/nominal_grasp.hpp"

namespace valvesim {
namespace {

using testing::OpenWaterScenario;
using testing::RunFor;

TEST(ConstraintSolver, AWarmStartedArmHoldingItsPoseConvergesInOneIteration) {
  Scenario s = OpenWaterScenario();
  s.sim.solver = "gauss_seidel";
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

// Valve 1 grasped at the nominal pose, the wrist rolling at `rate_rad_s` for `seconds`: what the
// wrist and the valve turned (the valve less: its friction rolls the free vehicle back).
struct Turned {
  double wrist_rad;
  double valve_rad;
  int fallbacks;
};
Turned TurnGrasped(const std::string& solver, double rate_rad_s, double seconds) {
  Scenario s;
  s.sim.solver = solver;
  StartAtNominalGrasp(&s, 1);
  World w(s);
  w.CloseGripper();
  RunFor(&w, 1.0, s.sim.physics_dt_s);
  EXPECT_EQ(w.gripper().phase, GripperPhase::kGrasped);
  const double valve0 = w.valve_angle_rad(1);
  const double wrist0 = w.joint_angles()[3];
  w.SetJointVelocityTargets(ArmJoints(0, 0, 0, rate_rad_s));
  RunFor(&w, seconds, s.sim.physics_dt_s);
  return {w.joint_angles()[3] - wrist0, w.valve_angle_rad(1) - valve0, w.solver_fallbacks()};
}

TEST(ConstraintSolver, BothSolversTurnTheGraspedValveAlikeTheDirectOneWithoutFallingBack) {
  const Turned direct = TurnGrasped("direct", 0.3, 3.0);
  const Turned iterative = TurnGrasped("gauss_seidel", 0.3, 3.0);
  std::printf(
      "[ measured ] wrist rolled / valve turned: direct %.5f / %.5f rad, gauss_seidel "
      "%.5f / %.5f rad\n",
      direct.wrist_rad, direct.valve_rad, iterative.wrist_rad, iterative.valve_rad);
  EXPECT_EQ(direct.fallbacks, 0);
  EXPECT_NEAR(direct.wrist_rad, 0.9, 0.01);
  EXPECT_GT(direct.valve_rad, 0.8);
  EXPECT_NEAR(direct.valve_rad, iterative.valve_rad, 1e-3);
  EXPECT_NEAR(direct.wrist_rad, iterative.wrist_rad, 1e-3);
}

// "hybrid", the default: Gauss-Seidel until the jaws hold, then the closed chain solved directly
// (no iteration, no fallback), Gauss-Seidel again once they let go.
TEST(ConstraintSolver, TheHybridSolverSolvesTheGraspedChainDirectlyAndIteratesOtherwise) {
  EXPECT_EQ(Scenario{}.sim.solver, "hybrid");
  Scenario s;
  StartAtNominalGrasp(&s, 1);
  World w(s);
  RunFor(&w, 0.05, s.sim.physics_dt_s);
  EXPECT_GT(w.solver_iterations_last_step(), 0);  // the servos' rows, warm-started
  w.CloseGripper();
  RunFor(&w, 1.0, s.sim.physics_dt_s);
  ASSERT_EQ(w.gripper().phase, GripperPhase::kGrasped);
  w.SetJointVelocityTargets(ArmJoints(0, 0, 0, 0.3));
  int most = 0;
  for (int i = 0; i < 1000; ++i) {
    w.Step();
    most = std::max(most, w.solver_iterations_last_step());
  }
  EXPECT_EQ(most, 0);
  EXPECT_EQ(w.solver_fallbacks(), 0);
  w.OpenGripper();
  w.SetJointVelocityTargets(ArmJoints::Zero());
  RunFor(&w, 0.05, s.sim.physics_dt_s);
  EXPECT_NE(w.gripper().phase, GripperPhase::kGrasped);
  EXPECT_GT(w.solver_iterations_last_step(), 0);

  // The turn itself is the direct solver's: the chain's rows are solved exactly either way.
  const Turned hybrid = TurnGrasped("hybrid", 0.3, 3.0);
  const Turned direct = TurnGrasped("direct", 0.3, 3.0);
  EXPECT_NEAR(hybrid.valve_rad, direct.valve_rad, 1e-4);
  EXPECT_NEAR(hybrid.wrist_rad, direct.wrist_rad, 1e-4);
  EXPECT_EQ(hybrid.fallbacks, 0);
}

TEST(ConstraintSolver, TheDirectSolverGivesBitIdenticalRunsWithTheHullInContact) {
  // A wall-sized panel the vehicle is pushed against: contact rows every step, the case whose
  // pivoting needs the contact compliance, and where a fallback could differ from run to run.
  const auto run = [] {
    Scenario s;
    s.sim.solver = "direct";
    PushAgainstAWall(&s);
    World w(s);
    RunFor(&w, 6.0, s.sim.physics_dt_s);
    EXPECT_GT(w.contact_stats().pairs_in_contact, 0);
    return std::make_pair(w.vehicle().X_WB.translation(), w.solver_fallbacks());
  };
  const auto [p1, fallbacks1] = run();
  const auto [p2, fallbacks2] = run();
  EXPECT_EQ(p1, p2);
  EXPECT_EQ(fallbacks1, fallbacks2);
  EXPECT_LT(fallbacks1, 60);  // of 6000 steps
}

}  // namespace
}  // namespace valvesim
