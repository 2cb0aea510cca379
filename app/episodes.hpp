#pragma once
// Episodes of a run: the pilot's demonstrations, learning, and the reproduction, sharing one
// way of building the perception. Used by `valvesim run` and `valvesim demos`.
//
// Seeds: demonstration k runs with the seed DemoSeed(scenario.seed, k), so its sensor noise,
// camera noise and pilot differ from the other demonstrations and from the reproduction, which
// uses the scenario's seed itself. Everything stays a function of (scenario, seed).
#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

#include "core/demonstration.hpp"
#include "core/dmp.hpp"
#include "core/dmp_report.hpp"
#include "core/scenario.hpp"
#include "scenarios/scenario_io.hpp"
#include "sim/perception.hpp"
#include "sim/run_observer.hpp"
#include "sim/run_summary.hpp"
#include "vision/stage_timer.hpp"

namespace valvesim {

/// LoadScenarioFile, then the checks only the physics can make (sim/initial_state.hpp): a
/// scenario every command that simulates it accepts. Throws ScenarioError.
Scenario LoadSimulatedScenario(const std::filesystem::path& file, const LoadOptions& options);

/// The seed of demonstration k of an experiment seeded with `seed`.
std::uint64_t DemoSeed(std::uint64_t seed, int k);

/// The perception camera.mode asks for: the rendered pipeline for "render", null otherwise
/// (the simulation then builds the noise model for "model", or has no camera for "off").
/// A clock, when given, measures the vision's stages.
std::unique_ptr<Perception> MakePerception(const Scenario& scenario, WallClock* clock);

struct DemoRecord {
  Demonstration demonstration;  // the recorded X_VE (estimated) during the pilot's reach
  RunSummary summary;           // outcome "demonstrated" when the pilot grasped the valve
};

/// Records `count` demonstrations with the pilot, one episode each; progress lines to `log`.
/// With a trace_dir, each episode's trajectory.csv and events.jsonl go to trace_dir/demo_NN/.
std::vector<DemoRecord> RecordDemonstrations(const Scenario& scenario, int count, std::ostream& log,
                                             const std::filesystem::path& trace_dir = {});

/// Where the model of a run comes from.
struct ModelSource {
  std::string kind;                  // where its demonstrations came from: "files", "pilot"
  std::vector<DemoRecord> recorded;  // the pilot's, when they were recorded now
  int demonstrations = 0;
  std::string model_file;  // dmp.model, when the model was loaded
  DmpReport report;        // its learning report (core/dmp_report.hpp)
};

/// The DMP to reproduce: the saved model of scenario.dmp.model (with the scenario's
/// reproduction fields, core/dmp_model.hpp), or learned from scenario.demonstrations.files, or
/// from pilot_count demonstrations recorded now. Either way it must pass its checks
/// (DmpReportProblem, rolled out at the control rate). Throws ScenarioError for an unreadable
/// or invalid model or demonstration file, UsageError for a model that fails its checks, and
/// ScenarioError naming demonstrations.pilot_count when no recorded demonstration succeeded;
/// Interrupted on SIGINT/SIGTERM.
DmpModel ObtainModel(const Scenario& scenario, std::ostream& log, ModelSource* source);

}  // namespace valvesim
