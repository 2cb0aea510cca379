#include "app/episodes.hpp"

#include <cstdio>
#include <ostream>
#include <stdexcept>

#include "app/commands.hpp"
#include "app/interrupt.hpp"
#include "app/rendered_perception.hpp"
#include "app/run_outputs.hpp"
#include "core/rng.hpp"
#include "scenarios/demonstration_io.hpp"
#include "scenarios/dmp_io.hpp"
#include "scenarios/scenario_io.hpp"
#include "sim/initial_state.hpp"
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

std::unique_ptr<Perception> MakePerception(const Scenario& scenario, WallClock* clock) {
  if (scenario.camera.mode != "render") return nullptr;
  auto perception = std::make_unique<RenderedPerception>(scenario);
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
    const auto perception = MakePerception(demo, nullptr);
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

namespace {

// The saved model, with the scenario's reproduction fields, as LearnDmp would have made it.
DmpModel LoadModel(const Scenario& scenario, ModelSource* source) {
  DmpModel model = LoadDmpModel(scenario.dmp.model);
  DmpParams& p = model.params;
  p.max_substep_s = scenario.dmp.max_substep_s;
  p.phase = scenario.dmp.phase;
  p.phase_stop_gain_per_m2 = scenario.dmp.phase_stop_gain_per_m2;
  p.phase_stop_rotation_weight_m_per_rad = scenario.dmp.phase_stop_rotation_weight_m_per_rad;
  if (const std::string problem = DmpModelProblem(model); !problem.empty()) {
    throw ScenarioError(scenario.dmp.model,
                        {{"", "cannot be reproduced with this scenario's dmp fields: " + problem}});
  }
  source->kind = model.demo_origin.empty() ? "model" : model.demo_origin;
  source->demonstrations = static_cast<int>(model.demo_durations_s.size());
  source->model_file = scenario.dmp.model;
  return model;
}

DmpModel LearnModel(const Scenario& scenario, std::ostream& log, ModelSource* source) {
  std::vector<Demonstration> demos;
  if (!scenario.demonstrations.files.empty()) {
    source->kind = "files";
    for (const auto& file : scenario.demonstrations.files)
      demos.push_back(ReadDemonstrationCsv(file));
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
  DmpModel model = LearnDmp(demos, scenario.dmp);
  model.demo_origin = source->kind;
  return model;
}

}  // namespace

DmpModel ObtainModel(const Scenario& scenario, std::ostream& log, ModelSource* source) {
  const bool saved = !scenario.dmp.model.empty();
  DmpModel model = saved ? LoadModel(scenario, source) : LearnModel(scenario, log, source);
  source->report = ReportOnDmp(model, 1.0 / scenario.sim.control_rate_hz);
  if (const std::string problem = DmpReportProblem(model, source->report); !problem.empty()) {
    throw UsageError(saved
                         ? "the model " + scenario.dmp.model + " fails its checks: " + problem
                         : "the DMP learned from the demonstrations fails its checks: " + problem);
  }
  return model;
}

}  // namespace valvesim
