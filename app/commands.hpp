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

enum ExitCode : int { kExitSuccess = 0, kExitTaskFailed = 1, kExitBadInput = 2, kExitInternal = 3 };

/// A user error in the command line itself (exit 2).
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Where shipped assets and scenarios live: $VALVESIM_DATA_DIR, else the source tree.
std::filesystem::path DataDir();

struct RunOptions {
  std::filesystem::path scenario;      // empty: the shipped nominal scenario
  std::filesystem::path out_dir = "out/run";
  std::vector<std::string> overrides;  // --set path=value
  std::optional<std::uint64_t> seed;
  bool progress = true;                // on stderr, only when it is a terminal
};

/// Learns (from the scenario's demonstration files, or from demonstrations the pilot records
/// now), reproduces, and writes the outputs in options.out_dir.
int RunCommand(const RunOptions& options, std::ostream& out);

struct DemosOptions {
  std::filesystem::path scenario;      // required
  std::filesystem::path out_dir = "out/demos";
  int count = 5;
  bool traces = false;                 // also each episode's trajectory.csv and events.jsonl
  std::vector<std::string> overrides;
  std::optional<std::uint64_t> seed;
};

/// Records `count` pilot demonstrations: out_dir/demo_NN.csv and out_dir/demos.json (and with
/// traces, out_dir/demo_NN/ with the episode's trajectory and events).
int DemosCommand(const DemosOptions& options, std::ostream& out);
int ValidateCommand(const std::vector<std::filesystem::path>& files,
                    const std::vector<std::string>& overrides, std::ostream& out);
/// validate --sets-file: every non-blank line of `sets_file` is one set of overrides (a JSON
/// array of "pointer=value" strings, as --set takes them, applied after `overrides`), checked
/// against every file in one process (a sweep's episodes). Each error line is prefixed with
/// "SETS_FILE:LINE: ". A line that is not such an array is a UsageError.
int ValidateOverrideSets(const std::vector<std::filesystem::path>& files,
                         const std::vector<std::string>& overrides,
                         const std::filesystem::path& sets_file, std::ostream& out);
int SchemaCommand(const std::filesystem::path& out_file, std::ostream& out);

}  // namespace valvesim
