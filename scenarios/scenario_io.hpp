#pragma once
// Loading, overriding and writing scenario files.
//
// Loading is strict and exhaustive: every problem in a file (syntax, unknown key, wrong type,
// out-of-range value, missing referenced file, violated cross-field constraint) is collected,
// and ScenarioError carries all of them, each naming the file, the JSON pointer, what was
// expected and what was found. Relative paths in a file resolve against the file's folder;
// path fields left at their defaults resolve against the data folder (the one holding assets/).
// "$schema" is accepted for editors: a relative reference is made absolute, an absent one
// becomes the data folder's scenarios/valvesim.schema.json; the run never reads it.
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/scenario.hpp"
#include "scenarios/json_archive.hpp"

namespace valvesim {

class ScenarioError : public std::runtime_error {
 public:
  ScenarioError(std::string source, std::vector<LoadError> errors);
  const std::string& source() const { return source_; }
  const std::vector<LoadError>& errors() const { return errors_; }

 private:
  std::string source_;
  std::vector<LoadError> errors_;
};

struct LoadOptions {
  std::filesystem::path data_dir;      // where default asset paths resolve
  std::vector<std::string> overrides;  // "json/pointer=value", applied in order
  bool override_seed = false;
  std::uint64_t seed = 0;
};

/// Loads `file` strictly, applies the overrides, validates (every field's bounds and every rule
/// of the field lists; referenced files exist and are not the scenario itself). Throws
/// ScenarioError with every problem found.
Scenario LoadScenarioFile(const std::filesystem::path& file, const LoadOptions& options);

/// Loads a scenario from JSON already in memory; `source` names it in errors and `base_dir`
/// resolves its relative paths. Throws ScenarioError.
Scenario LoadScenarioJson(const Json& j, const std::string& source,
                          const std::filesystem::path& base_dir, const LoadOptions& options);

/// Parses JSON text and loads it as LoadScenarioJson does. Throws ScenarioError.
Scenario LoadScenarioText(const std::string& text, const std::string& source,
                          const std::filesystem::path& base_dir, const LoadOptions& options);

/// Every field, defaults filled in, in declaration order.
Json ScenarioToJson(const Scenario& s);

/// The schema's file name in the data folder's scenarios/ (a scenario's default "$schema").
inline constexpr const char* kScenarioSchemaFileName = "valvesim.schema.json";

/// JSON Schema (draft 2020-12) of the scenario format.
Json ScenarioJsonSchema();

/// The largest input file read whole (scenarios, demonstrations, models, camera files):
/// a demonstration of ~900,000 rows; keeps every reader's memory bounded.
inline constexpr std::size_t kMaxInputFileBytes = std::size_t{64} << 20;

/// Reads a whole regular file of at most `max_bytes`; throws ScenarioError naming it when it is
/// missing, a folder, a device or pipe, a symbolic link loop, too large or unreadable.
std::string ReadTextFile(const std::filesystem::path& file,
                         std::size_t max_bytes = kMaxInputFileBytes);

}  // namespace valvesim
