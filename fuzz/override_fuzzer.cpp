// libFuzzer target: `--set path=value` overrides (scenarios/scenario_io.hpp) applied to the
// shipped nominal scenario. The input is up to 8 overrides, one per line. The loader either
// returns a scenario that passes ValidateScenario or throws ScenarioError.
#include <cstdint>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <string>

#include "scenarios/scenario_io.hpp"

using namespace valvesim;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string nominal =
      ReadTextFile(std::filesystem::path(VALVESIM_SOURCE_DIR) / "scenarios" / "nominal.json");
  LoadOptions options;
  options.data_dir = VALVESIM_SOURCE_DIR;
  std::istringstream lines(std::string(reinterpret_cast<const char*>(data), size));
  for (std::string line; std::getline(lines, line) && options.overrides.size() < 8;) {
    options.overrides.push_back(line);
  }
  const std::filesystem::path base = std::filesystem::path(VALVESIM_SOURCE_DIR) / "scenarios";
  try {
    const Scenario s = LoadScenarioText(nominal, "nominal.json", base, options);
    if (const auto issues = ValidateScenario(s); !issues.empty()) {
      std::cerr << "loaded, but ValidateScenario disagrees: " << issues[0].path << ": "
                << issues[0].message << "\n";
      std::abort();
    }
  } catch (const ScenarioError&) {
  }
  return 0;
}
