// `valvesim learn` through LearnCommand: the model it writes, its summary, and bad input.
#include "app/learn_command.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sstream>

#include "app/commands.hpp"
#include "dmp_synthetic_demos.hpp"
#include "scenarios/demonstration_io.hpp"
#include "scenarios/dmp_io.hpp"
#include "scenarios/output_files.hpp"
#include "scenarios/scenario_io.hpp"
#include "test_support.hpp"

namespace valvesim {
namespace {

using ::testing::HasSubstr;
using testing::TempDir;

class LearnCommandTest : public ::testing::Test {
 protected:
  LearnCommandTest() {
    int i = 0;
    for (const auto& d : testing::SyntheticDemos()) {
      files_.push_back(dir_ / ("demo" + std::to_string(i++) + ".csv"));
      WriteDemonstrationCsv(files_.back(), d);
    }
  }

  std::string Learn(LearnOptions o) {
    std::ostringstream out;
    EXPECT_EQ(LearnCommand(o, out), kExitSuccess);
    return out.str();
  }

  TempDir dir_;
  std::vector<std::filesystem::path> files_;
};

TEST_F(LearnCommandTest, WritesTheModelAndSummarises) {
  LearnOptions o;
  o.demos = files_;
  o.out_file = dir_ / "model.json";
  o.overrides = {"dmp/num_basis=25"};
  const std::string summary = Learn(o);
  EXPECT_THAT(summary, HasSubstr("5 demonstrations -> " + o.out_file.string()));
  EXPECT_THAT(summary, HasSubstr("Gaussians         25 "));
  EXPECT_THAT(summary, HasSubstr("eigenvalues in [5.00, 65.00] 1/s^2"));
  EXPECT_THAT(summary, HasSubstr("m to the demonstrations' mean"));
  const DmpModel model = LoadDmpModel(o.out_file);
  EXPECT_EQ(model.num_basis(), 25);
  EXPECT_EQ(model.demo_sources.front(), files_.front().string());
  // The printed RMS is the metric of a rollout at the control rate.
  const double rms = RmsToDemoMean(model, Rollout(model, model.start, 0.05, model.duration_s));
  EXPECT_LT(rms, 0.002);
  char expected[32];
  std::snprintf(expected, sizeof(expected), "RMS %.5f m", rms);
  EXPECT_THAT(summary, HasSubstr(expected));
}

TEST_F(LearnCommandTest, TakesParametersAndFilesFromAScenario) {
  // Relative demonstration paths resolve against the scenario's folder.
  const auto scenario = dir_.Write("s.json", R"({"demonstrations": {"files": ["demo0.csv",
      "demo1.csv", "demo2.csv"]}, "dmp": {"orientation": "quaternion", "kv_mode": "critical"}})");
  LearnOptions o;
  o.scenario = scenario;
  o.out_file = dir_ / "model.json";
  const std::string summary = Learn(o);
  EXPECT_THAT(summary, HasSubstr("3 demonstrations"));
  const DmpModel model = LoadDmpModel(o.out_file);
  EXPECT_EQ(model.params.orientation, "quaternion");
  EXPECT_DOUBLE_EQ(model.kv, 2.0 * std::sqrt(60.0));
}

TEST_F(LearnCommandTest, BadInputNamesTheFile) {
  LearnOptions o;
  o.out_file = dir_ / "model.json";
  o.demos = {files_[0], dir_.Write("bad.csv", std::string(kDemonstrationCsvHeader) +
                                                  "\n0,0,0,0,0,0,0\n1,0,0,x,0,0,0\n")};
  std::ostringstream out;
  try {
    LearnCommand(o, out);
    FAIL() << "no exception";
  } catch (const ScenarioError& e) {
    EXPECT_THAT(e.what(), HasSubstr((dir_ / "bad.csv").string() +
                                    ": line 3, column 4 (z_VE_V_m): expected a finite number"));
  }
  EXPECT_FALSE(std::filesystem::exists(o.out_file));

  o.demos = files_;
  o.overrides = {"dmp/kp_min=80"};
  try {
    LearnCommand(o, out);
    FAIL() << "no exception";
  } catch (const ScenarioError& e) {
    EXPECT_THAT(e.what(), HasSubstr("/dmp/kp_max: `dmp.kp_min <= dmp.kp_max`, got 80 > 65"));
  }
  o.overrides = {};
  o.out_file = dir_ / "absent" / "model.json";
  EXPECT_THROW(LearnCommand(o, out), OutputError);  // the file system's refusal, exit 2
  o.demos = {};
  o.out_file = dir_ / "model.json";
  EXPECT_THROW(LearnCommand(o, out), UsageError);
}

}  // namespace
}  // namespace valvesim
