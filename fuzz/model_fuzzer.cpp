// libFuzzer target: the DMP model loader (scenarios/dmp_io.hpp) on arbitrary bytes, as
// LoadDmpModel reads a file: strict JSON, then DmpModelFromJson. It either returns a model
// (DmpModelProblem empty) or throws ScenarioError.
#include <cstdint>
#include <cstdlib>
#include <iostream>
#include <string>

#include "scenarios/dmp_io.hpp"
#include "scenarios/scenario_io.hpp"

using namespace valvesim;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<LoadError> errors;
  const std::optional<Json> j =
      ParseJsonStrict(std::string_view(reinterpret_cast<const char*>(data), size), &errors);
  if (!j) return 0;
  try {
    const DmpModel m = DmpModelFromJson(*j, "fuzz.json");
    if (const std::string problem = DmpModelProblem(m); !problem.empty()) {
      std::cerr << "loaded an unusable model: " << problem << "\n";
      std::abort();
    }
  } catch (const ScenarioError&) {
  }
  return 0;
}
