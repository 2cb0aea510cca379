// The whole loop's speed: simulated seconds per wall second (the real-time factor) of a
// reproduction episode with each perception, and of the physics + navigation alone. Prints
// numbers; not a test.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <memory>

#include "app/episodes.hpp"
#include "core/dmp.hpp"
#include "scenarios/demonstration_io.hpp"
#include "scenarios/scenario_io.hpp"
#include "sim/simulation.hpp"
#include "tests/synthetic_demos.hpp"

namespace valvesim {
namespace {

Scenario BenchScenario(const std::string& camera_mode, double duration_s) {
  LoadOptions load;
  load.data_dir = VALVESIM_SOURCE_DIR;
  Scenario s = LoadScenarioJson(Json::object(), "bench", VALVESIM_SOURCE_DIR, load);
  s.camera.mode = camera_mode;
  s.sim.duration_s = duration_s;
  return s;
}

DmpModel BenchModel(const Scenario& s) {
  std::vector<Demonstration> demos;
  const Pose3 X_VE0 = testing::InitialX_VE(s);
  for (int k = 0; k < 4; ++k) demos.push_back(testing::SyntheticDemo(X_VE0, k, 4, 20.0 + 1.5 * k));
  return LearnDmp(demos, s.dmp);
}

void RunEpisodes(benchmark::State& state, const std::string& camera_mode, EpisodeSpec::Mode mode) {
  const Scenario s = BenchScenario(camera_mode, 10.0);
  const DmpModel model = BenchModel(s);
  double sim_s = 0.0;
  for (auto _ : state) {
    const auto perception = MakePerception(s, nullptr);
    Simulation sim(s, {.mode = mode, .model = &model}, {.perception = perception.get()});
    sim_s += sim.Run().sim_time_s;
  }
  state.counters["real_time_factor"] = benchmark::Counter(sim_s, benchmark::Counter::kIsRate);
  state.counters["us_per_physics_step"] = benchmark::Counter(
      sim_s / s.sim.physics_dt_s, benchmark::Counter::kIsRate | benchmark::Counter::kInvert,
      benchmark::Counter::OneK::kIs1000);
}

void BM_ReproduceRendered(benchmark::State& state) {
  RunEpisodes(state, "render", EpisodeSpec::Mode::kReproduce);
}
void BM_ReproduceDetectionModel(benchmark::State& state) {
  RunEpisodes(state, "model", EpisodeSpec::Mode::kReproduce);
}
void BM_PhysicsAndNavigationOnly(benchmark::State& state) {
  RunEpisodes(state, "off", EpisodeSpec::Mode::kPassive);
}

// Wall time: the rendered case's rasteriser runs on llvmpipe's own thread, which the main
// thread's CPU time would leave out.
BENCHMARK(BM_ReproduceRendered)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();
BENCHMARK(BM_ReproduceDetectionModel)->Unit(benchmark::kSecond)->Iterations(3)->UseRealTime();
BENCHMARK(BM_PhysicsAndNavigationOnly)->Unit(benchmark::kSecond)->Iterations(3)->UseRealTime();

}  // namespace
}  // namespace valvesim

BENCHMARK_MAIN();
