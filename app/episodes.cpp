#include "app/episodes.hpp"

#include <cstdio>
#include <ostream>
#include <stdexcept>

#include "app/interrupt.hpp"
#include "app/rendered_perception.hpp"
#include "app/run_outputs.hpp"
#include "core/rng.hpp"
#include "scenarios/demonstration_io.hpp"
#include "sim/initial_state.hpp"
#include "scenarios/scenario_io.hpp"
#include "sim/simulation.hpp"

namespace valvesim {

Scenario LoadSimulatedScenario(const std::filesystem::path& file, const LoadOptions& options) {
  Scenario s = LoadScenarioFile(file, options);
  std::vector<LoadError> errors;
  for (const ScenarioIssue& issue : InitialStateIssues(s)) {
    errors.push_back({issue.path, issue.message});
  }
  if (!errors.empty()) throw ScenarioError(file.string(), std::move(errors));
  return s;
}

std::uint64_t DemoSeed(std::uint64_t seed, int k) {
  return Rng(seed, "demonstration/" + std::to_string(k)).NextU64();
}

std::unique_ptr<Perception> MakePerception(const Scenario& scenario,
                                           const std::filesystem::path& frames_dir,
                                           int save_every, WallClock* clock) {
  if (scenario.camera.mode != "render") return nullptr;
  auto perception = std::make_unique<RenderedPerception>(scenario, frames_dir, save_every);
  if (clock) perception->MeasureWith(clock);
  return perception;
}

std::vector<DemoRecord> RecordDemonstrations(const Scenario& scenario, int count, std::ostream& log,
                                             const std::filesystem::path& trace_dir) {
  std::vector<DemoRecord> records;
  for (int k = 0; k < count; ++k) {
    Scenario demo = scenario;
    demo.seed = DemoSeed(scenario.seed, k);
    demo.perturbations.clear();  // the pilot demonstrates in calm water
    demo.sim.duration_s = std::max(scenario.sim.duration_s, scenario.pilot.timeout_s + 5.0);
    const auto perception = MakePerception(demo, {}, 0, nullptr);
    std::unique_ptr<RunRecorder> trace;
    if (!trace_dir.empty()) {
      char name[32];
      std::snprintf(name, sizeof(name), "demo_%02d", k);
      std::filesystem::create_directories(trace_dir / name);
      trace = std::make_unique<RunRecorder>(trace_dir / name, true);
    }
    Simulation sim(demo, {.mode = EpisodeSpec::Mode::kDemonstrate, .demo_index = k},
                   {.observer = trace.get(), .perception = perception.get()});
    while (sim.Step()) ThrowIfInterrupted();
    const RunSummary& summary = sim.summary();
    if (trace) trace->Commit();
    DemoRecord record{sim.intervention()->recording(), summary};
    log << "  demonstration " << k << ": " << summary.outcome << " after " << summary.sim_time_s
        << " s (" << record.demonstration.size() << " samples)\n";
    records.push_back(std::move(record));
  }
  return records;
}

DmpModel ObtainModel(const Scenario& scenario, std::ostream& log, ModelSource* source) {
  std::vector<Demonstration> demos;
  if (!scenario.demonstrations.files.empty()) {
    source->kind = "files";
    for (const auto& file : scenario.demonstrations.files) demos.push_back(ReadDemonstrationCsv(file));
  } else {
    source->kind = "pilot";
    log << "valvesim: recording " << scenario.demonstrations.pilot_count
        << " demonstrations with the pilot\n";
    source->recorded = RecordDemonstrations(scenario, scenario.demonstrations.pilot_count, log);
    for (const DemoRecord& r : source->recorded) {
      if (r.summary.success) demos.push_back(r.demonstration);
    }
  }
  source->demonstrations = static_cast<int>(demos.size());
  if (demos.empty()) {
    throw ScenarioError("the scenario", {{"/demonstrations/pilot_count",
                                          "expected a scenario the pilot can demonstrate in, got "
                                          "one where all " +
                                              std::to_string(source->recorded.size()) +
                                              " of its demonstrations failed (see the lines "
                                              "above); or give demonstrations.files"}});
  }
  return LearnDmp(demos, scenario.dmp);
}

}  // namespace valvesim
