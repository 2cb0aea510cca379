// Cost of one physics step (perturbations + hydrodynamics + Bullet step with the vehicle, the
// 4-link arm, the panel and its 4 valves, contacts bookkeeping), in several situations.
// Prints the time per step with Gauss-Seidel at sim.solver_iterations 30 and 10, the direct
// solver and "hybrid" (the default), with the iterations the warm-started solver ran on average.
#include <benchmark/benchmark.h>

#include <cstdint>

#include "core/arm_ik.hpp"
#include "sim/world.hpp"
#include "support/nominal_grasp.hpp"

namespace valvesim {
namespace {

// iterations 0: the direct solver; -1: "hybrid" (the default: 30 Gauss-Seidel iterations at
// most, direct while the jaws hold a valve); otherwise Gauss-Seidel with that many at most.
void SetSolver(Scenario* s, std::int64_t iterations) {
  s->sim.solver = iterations == 0 ? "direct" : iterations < 0 ? "hybrid" : "gauss_seidel";
  if (iterations > 0) s->sim.solver_iterations = static_cast<int>(iterations);
}

Scenario OpenWater(std::int64_t iterations) {
  Scenario s;
  s.panel.position_W_m = Vec3(50.0, 0.0, 5.0);
  SetSolver(&s, iterations);
  return s;
}

Scenario AtValve(std::int64_t iterations) {
  Scenario s;
  SetSolver(&s, iterations);
  StartAtNominalGrasp(&s, 1);
  return s;
}

// Steps the world for the benchmark, counting the Gauss-Seidel iterations it ran.
void StepAndCount(benchmark::State& state, World* w) {
  long iterations = 0;
  for (auto _ : state) {
    w->Step();
    iterations += w->solver_iterations_last_step();
  }
  state.counters["iterations"] =
      benchmark::Counter(static_cast<double>(iterations), benchmark::Counter::kAvgIterations);
  state.counters["fallbacks"] = w->solver_fallbacks();
}

void Warm(World* w, int steps) {
  for (int i = 0; i < steps; ++i) w->Step();
}

// Vehicle hovering, arm holding its pose, nothing touching.
void BM_StepHovering(benchmark::State& state, std::int64_t iterations) {
  const Scenario s = OpenWater(iterations);
  World w(s);
  Warm(&w, 100);
  StepAndCount(state, &w);
}

// Arm moving between two poses at the speed limit, thrusters on.
void BM_StepArmMoving(benchmark::State& state, std::int64_t iterations) {
  const Scenario s = OpenWater(iterations);
  World w(s);
  const std::array<double, 5> u = {0.3, 0.3, 0.2, 0.2, 0.1};
  w.SetThrusterCommands(u);
  const ArmJoints a(0.2, 0.9, -0.5, 1.0), b(0.6, 1.3, -0.1, -1.0);
  int i = 0;
  for (auto _ : state) {
    if (i % 4000 == 0) w.SetJointTargets((i / 4000) % 2 ? a : b);
    w.Step();
    ++i;
  }
}

// Valve grasped and turning with the wrist: the closed chain vehicle-arm-valve-panel.
void BM_StepGraspedTurning(benchmark::State& state, std::int64_t iterations) {
  const Scenario s = AtValve(iterations);
  World w(s);
  w.CloseGripper();
  Warm(&w, 1000);
  if (w.gripper().phase != GripperPhase::kGrasped) state.SkipWithError("no grasp");
  w.SetJointVelocityTargets(ArmJoints(0, 0, 0, 0.5));
  StepAndCount(state, &w);
}

// Vehicle pushed against a wall-sized panel: hull and arm in contact every step.
void BM_StepInContact(benchmark::State& state, std::int64_t iterations) {
  Scenario s;
  SetSolver(&s, iterations);
  PushAgainstAWall(&s);
  s.sim.duration_s = 7200.0;
  World w(s);
  Warm(&w, 8000);
  if (w.contact_stats().pairs_in_contact == 0) state.SkipWithError("not in contact");
  StepAndCount(state, &w);
  state.counters["pairs_in_contact"] = w.contact_stats().pairs_in_contact;
}

#define VALVESIM_SOLVER_CASES(bm)                                  \
  BENCHMARK_CAPTURE(bm, 30, 30)->Unit(benchmark::kMicrosecond);    \
  BENCHMARK_CAPTURE(bm, 10, 10)->Unit(benchmark::kMicrosecond);    \
  BENCHMARK_CAPTURE(bm, direct, 0)->Unit(benchmark::kMicrosecond); \
  BENCHMARK_CAPTURE(bm, hybrid, -1)->Unit(benchmark::kMicrosecond)

VALVESIM_SOLVER_CASES(BM_StepHovering);
VALVESIM_SOLVER_CASES(BM_StepArmMoving);
VALVESIM_SOLVER_CASES(BM_StepGraspedTurning);
VALVESIM_SOLVER_CASES(BM_StepInContact);

}  // namespace
}  // namespace valvesim

BENCHMARK_MAIN();
