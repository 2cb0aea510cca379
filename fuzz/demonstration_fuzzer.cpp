// libFuzzer target: the demonstration CSV reader (scenarios/demonstration_io.hpp), then
// learning from what it accepts (core/dmp.hpp, with a small model so that an input runs in
// milliseconds). The reader either returns a demonstration or throws ScenarioError; learning
// either returns a usable model (DmpModelProblem empty) or throws std::invalid_argument.
#include <cstdint>
#include <cstdlib>
#include <iostream>
#include <stdexcept>
#include <string>

#include "core/dmp.hpp"
#include "scenarios/demonstration_io.hpp"
#include "scenarios/scenario_io.hpp"

using namespace valvesim;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Demonstration d;
  try {
    d = ParseDemonstrationCsv(std::string_view(reinterpret_cast<const char*>(data), size),
                              "fuzz.csv");
  } catch (const ScenarioError&) {
    return 0;
  }
  DmpParams params;
  params.num_basis = 5;
  params.num_samples = 40;
  try {
    const DmpModel model = LearnDmp({d}, params);
    if (const std::string problem = DmpModelProblem(model); !problem.empty()) {
      std::cerr << "learnt an unusable model: " << problem << "\n";
      std::abort();
    }
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
