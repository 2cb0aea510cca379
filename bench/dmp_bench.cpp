// Cost of the DMP: the acceleration query, one reproduction step of the closed loop, and
// learning. The target case is learning from 8 demonstrations of 500 samples, 6-D, 30
// Gaussians (BM_LearnDmp/8/500/500/...) and one integration substep (BM_DmpReproducerStep with
// dt = max_substep_s = 10 ms). Learning is repeated in process, so it measures the arithmetic
// and the allocator's reuse of ~350 kB; a first call also pays the page faults of that memory.
// The numbers and what bounds them: docs/dmp.md, "Speed".
#include <benchmark/benchmark.h>

#include "core/dmp.hpp"
#include "tests/dmp_synthetic_demos.hpp"

namespace valvesim {
namespace {

std::vector<Demonstration> Demos(int count, int samples) {
  testing::SyntheticDemoOptions o;
  o.count = count;
  o.samples = samples;
  return testing::SyntheticDemos(o);
}

const char* Orientation(std::int64_t quaternion) { return quaternion != 0 ? "quaternion" : "rpy"; }

DmpModel Model(int num_basis, const char* orientation) {
  DmpParams p;
  p.num_basis = num_basis;
  p.orientation = orientation;
  return LearnDmp(Demos(5, 400), p);
}

// Acceleration of Eq. 1 at a phase time sweeping the movement; args: K, quaternion (0/1).
void BM_DmpAccelerationQuery(benchmark::State& state) {
  DmpReproducer rep(Model(static_cast<int>(state.range(0)), Orientation(state.range(1))));
  const double T = rep.model().duration_s;
  double tau = 0.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(rep.Acceleration(tau));
    tau = tau < T ? tau + 0.01 : 0.0;
  }
}
BENCHMARK(BM_DmpAccelerationQuery)->Args({25, 0})->Args({30, 0})->Args({30, 1});

// One closed-loop step; args: K, dt in ms (substeps of <= 10 ms), phase stopping (0/1),
// quaternion (0/1). dt = 10 ms is one integration substep.
void BM_DmpReproducerStep(benchmark::State& state) {
  DmpParams p;
  p.num_basis = static_cast<int>(state.range(0));
  p.phase = state.range(2) != 0 ? "stopping" : "time";
  p.orientation = Orientation(state.range(3));
  DmpReproducer rep(LearnDmp(Demos(5, 400), p));
  const double dt_s = static_cast<double>(state.range(1)) * 1e-3;
  const Vec6 actual = rep.model().start;
  for (auto _ : state) {
    const DmpStep& s = rep.Step(dt_s, &actual);
    if (s.t_s > 2.0 * rep.model().duration_s) rep.Reset(rep.model().start);
    benchmark::DoNotOptimize(s.x);
  }
}
BENCHMARK(BM_DmpReproducerStep)
    ->Args({30, 10, 0, 0})
    ->Args({30, 10, 0, 1})
    ->Args({30, 50, 0, 0})
    ->Args({30, 50, 1, 0});

// Learning; args: demonstrations, raw samples per demonstration, dmp.num_samples, learned
// stiffness (0: scalar), quaternion (0/1).
void BM_LearnDmp(benchmark::State& state) {
  const auto demos = Demos(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  DmpParams p;
  p.num_samples = static_cast<int>(state.range(2));
  p.stiffness = state.range(3) != 0 ? "learned" : "scalar";
  p.orientation = Orientation(state.range(4));
  for (auto _ : state) benchmark::DoNotOptimize(LearnDmp(demos, p));
}
BENCHMARK(BM_LearnDmp)
    ->Args({8, 500, 500, 1, 0})
    ->Args({8, 500, 500, 1, 1})
    ->Args({8, 500, 500, 0, 0})
    ->Args({5, 2000, 500, 1, 0})
    ->Args({5, 2000, 2000, 1, 0})
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace valvesim

BENCHMARK_MAIN();
