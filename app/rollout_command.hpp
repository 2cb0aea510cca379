#pragma once
// `valvesim rollout MODEL -o rollout.csv [--from x,y,z,roll,pitch,yaw] [--duration S] [--dt S]`:
// an offline reproduction of a saved model (scenarios/dmp_io.hpp) with plain time, for
// inspection and plotting (scripts/plot.py rollout). It starts at rest at the model's mean
// start pose, or at --from (m and rad, the pose of E in the valve frame V), and lasts 2 T by
// default (T: the model's duration), so the behaviour after the demonstrations' end shows.
// The output is a demonstration file (docs/demonstration_format.md): it can be plotted beside
// the demonstrations, compared, or learned from. Prints the model's learning report and how
// far this rollout ends from the goal.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <iosfwd>
#include <optional>
#include <string>

namespace valvesim {

struct RolloutOptions {
  std::filesystem::path model_file;  // required
  std::filesystem::path out_file;    // required
  std::string from;                  // "x,y,z,roll,pitch,yaw" (m, rad); empty: model start
  std::optional<double> duration_s;  // default: 2 T
  double dt_s = 0.05;                // sample period, s
};

/// Registers the `rollout` subcommand on `app`, filling `options`; returns the subcommand.
CLI::App* AddRolloutSubcommand(CLI::App* app, RolloutOptions* options);

/// Runs it. Returns kExitSuccess. An unreadable or invalid model throws ScenarioError naming
/// the file; a malformed --from, a non-positive --dt or --duration, more than 10^7 samples, or
/// an output folder that does not exist throw UsageError (exit 2). Nothing is written then.
int RolloutCommand(const RolloutOptions& options, std::ostream& out);

}  // namespace valvesim
