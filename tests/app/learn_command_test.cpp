// `valvesim learn` through LearnCommand: the model it writes, its summary, and bad input.
#include "app/learn_command.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sstream>

#include "app/commands.hpp"
#include "core/dmp_report.hpp"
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

TEST_F(LearnCommandTest, WritesTheModelAndItsReport) {
  LearnOptions o;
  o.demos = files_;
  o.out_file = dir_ / "model.json";
  o.overrides = {"dmp/num_basis=25"};
  const std::string summary = Learn(o);
  EXPECT_THAT(summary, HasSubstr("valvesim learn: 5 demonstrations\n"));
  EXPECT_THAT(summary, HasSubstr("Gaussians         25, width 0.7 spacings"));
  EXPECT_THAT(summary, HasSubstr("eigenvalues in [5.00, 65.00] 1/s^2"));
  EXPECT_THAT(summary, HasSubstr("  verdict           ok\n"));
  EXPECT_THAT(summary, HasSubstr("written           " + o.out_file.string() + ", " +
                                 (dir_ / "model.report.json").string()));
  const DmpModel model = LoadDmpModel(o.out_file);
  EXPECT_EQ(model.num_basis(), 25);
  EXPECT_EQ(model.demo_sources.front(), files_.front().string());
  EXPECT_EQ(model.demo_origin, "files");
  // The printed and written numbers are those of a rollout at the control rate (20 Hz).
  const DmpReport r = ReportOnDmp(model, 0.05);
  EXPECT_LT(r.fit_rms_m, 0.002);
  char expected[96];
  std::snprintf(expected, sizeof(expected), "RMS %.5f m (max %.5f)", r.fit_rms_m, r.fit_max_m);
  EXPECT_THAT(summary, HasSubstr(expected));
  std::snprintf(expected, sizeof(expected), "condition number %.3g\n", r.condition_number);
  EXPECT_THAT(summary, HasSubstr(expected));
  std::snprintf(expected, sizeof(expected), "after T (to 2 T)  at most %.3g m",
                r.post_end_deviation_m);
  EXPECT_THAT(summary, HasSubstr(expected));
  const Json report = Json::parse(testing::ReadFile(dir_ / "model.report.json"));
  EXPECT_EQ(report, DmpReportToJson(model, r));
  EXPECT_EQ(report["verdict"], "ok");
  EXPECT_EQ(report["fit_rms_m"].get<double>(), r.fit_rms_m);
}

// The issue's case: a basis so wide it is ill-conditioned. Refused, nothing written, and the
// message names the cause and the parameter.
TEST_F(LearnCommandTest, RefusesAnIllConditionedFit) {
  LearnOptions o;
  o.demos = files_;
  o.out_file = dir_ / "model.json";
  o.overrides = {"dmp/basis_width=2.7"};
  std::ostringstream out;
  try {
    LearnCommand(o, out);
    FAIL() << "no exception";
  } catch (const UsageError& e) {
    EXPECT_THAT(e.what(), HasSubstr("learn: refusing the model, nothing written: the Gaussian "
                                    "basis is ill-conditioned: condition number "));
    EXPECT_THAT(e.what(), HasSubstr("lower dmp.basis_width (now 2.7"));
  }
  EXPECT_THAT(out.str(), HasSubstr("  verdict           refused\n"));
  EXPECT_FALSE(std::filesystem::exists(o.out_file));
  EXPECT_FALSE(std::filesystem::exists(dir_ / "model.report.json"));
}

// Demonstrations cut off in full motion: the reproduction overshoots the goal after T.
TEST_F(LearnCommandTest, RefusesAFitThatLeavesTheGoalAfterT) {
  testing::SyntheticDemoOptions fast;
  fast.mean_duration_s = 3.0;
  fast.duration_spread_s = 0.3;
  LearnOptions o;
  int i = 0;
  for (auto d : testing::SyntheticDemos(fast)) {
    const std::size_t keep = d.size() * 6 / 10;
    d.t_s.resize(keep);
    d.p_VE_V_m.resize(keep);
    d.rpy_VE_rad.resize(keep);
    o.demos.push_back(dir_ / ("cut" + std::to_string(i++) + ".csv"));
    WriteDemonstrationCsv(o.demos.back(), d);
  }
  o.out_file = dir_ / "cut.json";
  std::ostringstream out;
  try {
    LearnCommand(o, out);
    FAIL() << "no exception";
  } catch (const UsageError& e) {
    EXPECT_THAT(e.what(), HasSubstr("the reproduction does not stay at the goal after the "
                                    "demonstrations' duration T = "));
    EXPECT_THAT(e.what(), HasSubstr("dmp.kv_mode \"critical\""));
  }
  EXPECT_FALSE(std::filesystem::exists(o.out_file));
  // The remedy it names works.
  o.overrides = {"dmp/kv_mode=critical"};
  EXPECT_THAT(Learn(o), HasSubstr("verdict           ok"));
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
