// libFuzzer target: the scenario loader (scenarios/scenario_io.hpp) on arbitrary bytes.
// Properties: the loader either returns a scenario or throws ScenarioError (anything else
// escapes and is a finding); a scenario it returns passes the in-memory check
// (ValidateScenario: validate, the loader and the field lists agree), and its resolved JSON
// loads back to the same JSON.
#include <cstdint>
#include <cstdlib>
#include <iostream>
#include <string>

#include "scenarios/scenario_io.hpp"

using namespace valvesim;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  LoadOptions options;
  options.data_dir = VALVESIM_SOURCE_DIR;
  const std::filesystem::path base = std::filesystem::path(VALVESIM_SOURCE_DIR) / "scenarios";
  Scenario s;
  try {
    s = LoadScenarioText(text, "fuzz.json", base, options);
  } catch (const ScenarioError&) {
    return 0;
  }
  const auto issues = ValidateScenario(s);
  if (!issues.empty()) {
    std::cerr << "loaded, but ValidateScenario disagrees: " << issues[0].path << ": "
              << issues[0].message << "\n";
    std::abort();
  }
  const Json resolved = ScenarioToJson(s);
  const Scenario again = LoadScenarioJson(resolved, "resolved", base, options);
  if (ScenarioToJson(again) != resolved) {
    std::cerr << "the resolved scenario does not load back to itself\n";
    std::abort();
  }
  return 0;
}
