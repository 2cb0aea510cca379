// Cost of the DMP: the acceleration query and the reproduction step of the closed loop, and
// learning from 5 demonstrations of 2000 samples (DESIGN.md, "Costs": ~0.4 us per 6-D x 25
// query, ~4.5 ms to learn).
#include <benchmark/benchmark.h>

#include "core/dmp.hpp"
#include "tests/dmp_synthetic_demos.hpp"

namespace valvesim {
namespace {

std::vector<Demonstration> Demos(int samples) {
  testing::SyntheticDemoOptions o;
  o.samples = samples;
  return testing::SyntheticDemos(o);
}

DmpModel Model(int num_basis, const char* orientation) {
  DmpParams p;
  p.num_basis = num_basis;
  p.orientation = orientation;
  return LearnDmp(Demos(400), p);
}

// Acceleration of Eq. 1 at a phase time sweeping the movement; args: K, quaternion (0/1).
void BM_DmpAccelerationQuery(benchmark::State& state) {
  const bool quaternion = state.range(1) != 0;
  DmpReproducer rep(Model(static_cast<int>(state.range(0)), quaternion ? "quaternion" : "rpy"));
  const double T = rep.model().duration_s;
  double tau = 0.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(rep.Acceleration(tau));
    tau = tau < T ? tau + 0.01 : 0.0;
  }
}
BENCHMARK(BM_DmpAccelerationQuery)->Args({25, 0})->Args({30, 0})->Args({30, 1});

// One closed-loop step; args: K, dt in ms (substeps of <= 10 ms), phase stopping (0/1).
void BM_DmpReproducerStep(benchmark::State& state) {
  DmpParams p;
  p.num_basis = static_cast<int>(state.range(0));
  p.phase = state.range(2) != 0 ? "stopping" : "time";
  DmpReproducer rep(LearnDmp(Demos(400), p));
  const double dt_s = static_cast<double>(state.range(1)) * 1e-3;
  const Vec6 actual = rep.model().start;
  for (auto _ : state) {
    const DmpStep& s = rep.Step(dt_s, &actual);
    if (s.t_s > 2.0 * rep.model().duration_s) rep.Reset(rep.model().start);
    benchmark::DoNotOptimize(s.x);
  }
}
BENCHMARK(BM_DmpReproducerStep)->Args({30, 10, 0})->Args({30, 50, 0})->Args({30, 50, 1});

// Learning from 5 demonstrations; args: raw samples per demonstration, dmp.num_samples.
void BM_LearnDmp(benchmark::State& state) {
  const auto demos = Demos(static_cast<int>(state.range(0)));
  DmpParams p;
  p.num_samples = static_cast<int>(state.range(1));
  for (auto _ : state) benchmark::DoNotOptimize(LearnDmp(demos, p));
}
BENCHMARK(BM_LearnDmp)->Args({2000, 500})->Args({2000, 2000})->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace valvesim

BENCHMARK_MAIN();
