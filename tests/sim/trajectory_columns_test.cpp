// The codes of trajectory.csv's task_phase and control_level columns are documented in
// README.md ("Outputs") and used by scripts/plot.py: both must name what the code names.
#include <gtest/gtest.h>

#include <string>

#include "core/hierarchical_controller.hpp"
#include "core/intervention.hpp"
#include "test_support.hpp"

namespace valvesim {
namespace {

constexpr int kNumTaskPhases = 8;     // TaskPhase::kWaitForValve .. kRetreat
constexpr int kNumControlLevels = 4;  // ControlLevel::kArm .. kBackOff

template <class F>
std::string ReadmeCodes(const char* column, int count, F&& name) {
  std::string text = column;
  for (int i = 0; i < count; ++i) {
    text += (i == 0 ? " " : ", ") + std::to_string(i) + " `" + name(i) + "`";
  }
  return text;
}

template <class F>
std::string PythonNames(const char* constant, int count, F&& name) {
  std::string text = std::string(constant) + " = (";
  for (int i = 0; i < count; ++i) text += (i == 0 ? "\"" : ", \"") + std::string(name(i)) + "\"";
  return text + ")";
}

const char* PhaseName(int i) { return TaskPhaseName(static_cast<TaskPhase>(i)); }
const char* LevelName(int i) { return ControlLevelName(static_cast<ControlLevel>(i)); }

TEST(TrajectoryCodes, TheReadmeNamesEveryCodeAsTheCodeDoes) {
  const std::string readme = testing::ReadFile(testing::SourceDir() / "README.md");
  const std::string phases = ReadmeCodes("task_phase", kNumTaskPhases, PhaseName);
  const std::string levels = ReadmeCodes("control_level", kNumControlLevels, LevelName);
  EXPECT_NE(readme.find(phases), std::string::npos) << "README.md should say: " << phases;
  EXPECT_NE(readme.find(levels), std::string::npos) << "README.md should say: " << levels;
  EXPECT_STREQ(PhaseName(kNumTaskPhases), "?") << "a new phase: document its code";
  EXPECT_STREQ(LevelName(kNumControlLevels), "unknown") << "a new level: document its code";
}

TEST(TrajectoryCodes, PlotPyNamesEveryCodeAsTheCodeDoes) {
  const std::string plot = testing::ReadFile(testing::SourceDir() / "scripts" / "plot.py");
  const std::string phases = PythonNames("TASK_PHASES", kNumTaskPhases, PhaseName);
  const std::string levels = PythonNames("CONTROL_LEVELS", kNumControlLevels, LevelName);
  EXPECT_NE(plot.find(phases), std::string::npos) << "scripts/plot.py should say: " << phases;
  EXPECT_NE(plot.find(levels), std::string::npos) << "scripts/plot.py should say: " << levels;
}

}  // namespace
}  // namespace valvesim
