// Cost of one physics step (perturbations + hydrodynamics + Bullet step with the vehicle, the
// 4-link arm, the panel and its 4 valves, contacts bookkeeping), in several situations.
// Prints the time per step; the solver-iteration variants show what sim.solver_iterations buys.
#include <benchmark/benchmark.h>

#include "core/arm_ik.hpp"
#include "sim/world.hpp"
#include "support/nominal_grasp.hpp"

namespace valvesim {
namespace {

Scenario OpenWater(int iterations) {
  Scenario s;
  s.panel.position_W_m = Vec3(50.0, 0.0, 5.0);
  s.sim.solver_iterations = iterations;
  return s;
}

Scenario AtValve(int iterations) {
  Scenario s;
  s.sim.solver_iterations = iterations;
  StartAtNominalGrasp(&s, 1);
  return s;
}

void Warm(World* w, int steps) {
  for (int i = 0; i < steps; ++i) w->Step();
}

// Vehicle hovering, arm holding its pose, nothing touching.
void BM_StepHovering(benchmark::State& state) {
  const Scenario s = OpenWater(static_cast<int>(state.range(0)));
  World w(s);
  Warm(&w, 100);
  for (auto _ : state) w.Step();
}
BENCHMARK(BM_StepHovering)->Arg(10)->Arg(30)->Unit(benchmark::kMicrosecond);

// Arm moving between two poses at the speed limit, thrusters on.
void BM_StepArmMoving(benchmark::State& state) {
  const Scenario s = OpenWater(static_cast<int>(state.range(0)));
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
BENCHMARK(BM_StepArmMoving)->Arg(10)->Arg(30)->Unit(benchmark::kMicrosecond);

// Valve grasped and turning with the wrist: the closed chain vehicle-arm-valve-panel.
void BM_StepGraspedTurning(benchmark::State& state) {
  const Scenario s = AtValve(static_cast<int>(state.range(0)));
  World w(s);
  w.CloseGripper();
  Warm(&w, 1000);
  if (w.gripper().phase != GripperPhase::kGrasped) state.SkipWithError("no grasp");
  w.SetJointVelocityTargets(ArmJoints(0, 0, 0, 0.5));
  for (auto _ : state) w.Step();
}
BENCHMARK(BM_StepGraspedTurning)->Arg(10)->Arg(30)->Unit(benchmark::kMicrosecond);

// Vehicle pushed against a wall-sized panel: hull and arm in contact every step.
void BM_StepInContact(benchmark::State& state) {
  Scenario s;
  s.sim.solver_iterations = static_cast<int>(state.range(0));
  s.panel.width_m = 3.0;
  s.panel.height_m = 3.0;
  PushParams push;
  push.duration_s = 3600.0;
  push.force_N = Vec3(120.0, 0.0, 0.0);
  push.frame = "world";
  s.sim.duration_s = 7200.0;
  s.perturbations.push_back(push);
  World w(s);
  Warm(&w, 8000);
  if (w.contact_stats().pairs_in_contact == 0) state.SkipWithError("not in contact");
  for (auto _ : state) w.Step();
  state.counters["pairs_in_contact"] = w.contact_stats().pairs_in_contact;
}
BENCHMARK(BM_StepInContact)->Arg(10)->Arg(30)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace valvesim

BENCHMARK_MAIN();
