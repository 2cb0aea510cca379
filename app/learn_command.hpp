#pragma once
// `valvesim learn DEMOS... -o model.json [--scenario FILE] [--set dmp/num_basis=25 ...]`:
// learns a DMP (core/dmp.hpp) from demonstration CSV files (docs/demonstration_format.md),
// checks it (core/dmp_report.hpp) and saves it as a model file (scenarios/dmp_io.hpp) with
// its learning report beside it (model.report.json). The parameters are the "dmp" section of
// the scenario (its defaults without --scenario), with the overrides applied; without DEMOS
// the scenario's demonstrations.files are used. Prints the report: demonstrations, basis and
// condition number, stiffness, attractors, the fit of a rollout at the control rate to the
// demonstrations' mean (per coordinate and geodesic), the state at T and after it.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

#include "core/dmp_report.hpp"

namespace valvesim {

struct LearnOptions {
  std::vector<std::filesystem::path> demos;  // demonstration CSV files
  std::filesystem::path out_file;            // the model file to write (required)
  std::filesystem::path scenario;            // optional: parameters and demonstration files
  std::vector<std::string> overrides;        // --set json/pointer=value, e.g. dmp/num_basis=25
};

/// Registers the `learn` subcommand on `app`, filling `options`; returns the subcommand.
CLI::App* AddLearnSubcommand(CLI::App* app, LearnOptions* options);

/// Runs it. Returns kExitSuccess; bad input (an unreadable or malformed file, invalid
/// parameters, no demonstrations, an output folder that does not exist) throws ScenarioError
/// or UsageError naming the file (exit 2). A model that fails its checks (ill-conditioned
/// basis, a reproduction that leaves the goal after T) throws UsageError naming the cause and
/// the parameter to change, after printing its report; nothing is written then.
int LearnCommand(const LearnOptions& options, std::ostream& out);

/// The report as `learn` prints it (also used by `rollout`): one line per topic, indented.
void PrintDmpReport(const DmpModel& model, const DmpReport& report, std::ostream& out);

}  // namespace valvesim
