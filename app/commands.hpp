#pragma once
// The valvesim subcommands, callable from main and from tests. Each returns the process exit
// code (0 success, 1 task failed, 2 bad input, 3 internal error); bad input is thrown as
// ScenarioError (or UsageError) and mapped to 2 by main.
#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace valvesim {

/// Exit codes: 2 is everything caused by the input, the file system or the machine (a message
/// says what and where); 3 only a genuine bug; 128 + N a stop by signal N (130 SIGINT, 143
/// SIGTERM), with nothing published.
enum ExitCode : int { kExitSuccess = 0, kExitTaskFailed = 1, kExitBadInput = 2, kExitInternal = 3 };

/// `demos -n`: at most this many recordings (each is a whole simulated episode).
inline constexpr int kMaxDemosCount = 100;

/// Parses a --seed: a decimal integer in [0, 2^64 - 1], nothing else (no sign, no wrap-around).
/// Throws UsageError naming the option.
std::uint64_t ParseSeed(const std::string& text, const std::string& option = "--seed");

/// A user error in the command line itself (exit 2).
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Where shipped assets and scenarios live: $VALVESIM_DATA_DIR; else, for an installed valvesim,
/// <prefix>/share/valvesim beside <prefix>/bin (found from the running executable, when it holds
/// scenarios/valvesim.schema.json); else the source tree the build came from.
std::filesystem::path DataDir();

struct RunOptions {
  /// The episode: kReproduce learns (or loads) the DMP and runs the intervention; kPassive runs
  /// no controller at all (vehicle dynamics, sensors, camera and navigation only) for
  /// sim.duration_s, needing no demonstrations.
  enum class Mode { kReproduce, kPassive };
  Mode mode = Mode::kReproduce;
  std::filesystem::path scenario;  // empty: the shipped nominal scenario
  std::filesystem::path out_dir = "out/run";
  std::vector<std::string> overrides;  // --set path=value
  std::optional<std::uint64_t> seed;
  bool progress = true;         // on stderr, only when it is a terminal
  std::filesystem::path model;  // a saved model to reproduce (sets dmp.model)
  std::filesystem::path bag;    // also the run as a ROS bag (app/bag_export.hpp); empty: none
};

/// Learns (from the scenario's demonstration files, or from demonstrations the pilot records
/// now) or loads the model of dmp.model (options.model), checks it, reproduces, and writes the
/// outputs in options.out_dir. In Mode::kPassive there is no model (options.model is then a
/// UsageError) and the outputs are the same but model.json and demos/. Reproducing a saved model
/// gives the same bytes as learning it again from the same demonstrations and scenario (but for
/// scenario.resolved.json, which names the model, and timing.json).
int RunCommand(const RunOptions& options, std::ostream& out);

struct DemosOptions {
  std::filesystem::path scenario;  // required
  std::filesystem::path out_dir = "out/demos";
  int count = 5;
  bool traces = false;  // also each episode's trajectory.csv and events.jsonl
  std::vector<std::string> overrides;
  std::optional<std::uint64_t> seed;
};

/// Records `count` pilot demonstrations: out_dir/demo_NN.csv and out_dir/demos.json (and with
/// traces, out_dir/demo_NN/ with the episode's trajectory and events), published as a whole.
int DemosCommand(const DemosOptions& options, std::ostream& out);
int ValidateCommand(const std::vector<std::filesystem::path>& files,
                    const std::vector<std::string>& overrides, std::ostream& out);
/// validate --sets-file: every non-blank line of `sets_file` is one set of overrides (a JSON
/// array of "pointer=value" strings, as --set takes them, applied after `overrides`), checked
/// against every file in one process (a sweep's episodes). Each error line is prefixed with
/// "SETS_FILE:LINE: ". Each set is checked as validate checks (fields, the initial state, the
/// files the scenario names). A line that is not such an array is a UsageError.
int ValidateOverrideSets(const std::vector<std::filesystem::path>& files,
                         const std::vector<std::string>& overrides,
                         const std::filesystem::path& sets_file, std::ostream& out);
int SchemaCommand(const std::filesystem::path& out_file, std::ostream& out);

}  // namespace valvesim
