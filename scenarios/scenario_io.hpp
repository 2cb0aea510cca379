#pragma once
// Loading, overriding and writing scenario files.
//
// Loading is strict and exhaustive: every problem in a file (syntax, unknown key, wrong type,
// out-of-range value, missing referenced file, violated cross-field constraint) is collected,
// and ScenarioError carries all of them, each naming the file, the JSON pointer, what was
// expected and what was found. Relative paths in a file resolve against the file's folder;
// path fields left at their defaults resolve against the data folder (the one holding assets/).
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
  std::filesystem::path data_dir;            // where default asset paths resolve
  std::vector<std::string> overrides;        // "json/pointer=value", applied in order
  bool override_seed = false;
  std::uint64_t seed = 0;
};

/// Loads `file` strictly, applies the overrides, validates. Throws ScenarioError.
Scenario LoadScenarioFile(const std::filesystem::path& file, const LoadOptions& options);

/// Loads a scenario from JSON already in memory; `source` names it in errors and `base_dir`
/// resolves its relative paths. Throws ScenarioError.
Scenario LoadScenarioJson(const Json& j, const std::string& source,
                          const std::filesystem::path& base_dir, const LoadOptions& options);

/// Every field, defaults filled in, in declaration order.
Json ScenarioToJson(const Scenario& s);

/// JSON Schema (draft 2020-12) of the scenario format.
Json ScenarioJsonSchema();

/// Reads a whole file; throws ScenarioError naming it when it cannot be read.
std::string ReadTextFile(const std::filesystem::path& file);

}  // namespace valvesim
