#pragma once
// `valvesim learn DEMOS... -o model.json [--scenario FILE] [--set dmp/num_basis=25 ...]`:
// learns a DMP (core/dmp.hpp) from demonstration CSV files (docs/demonstration_format.md)
// and saves it as a model file (scenarios/dmp_io.hpp). The parameters are the "dmp" section
// of the scenario (its defaults without --scenario), with the overrides applied; without
// DEMOS the scenario's demonstrations.files are used. Prints a short summary: demonstrations,
// durations, Gaussians, stiffness range, and the RMS distance of a rollout to the
// demonstrations' mean.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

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
/// or UsageError naming the file (exit 2).
int LearnCommand(const LearnOptions& options, std::ostream& out);

}  // namespace valvesim
