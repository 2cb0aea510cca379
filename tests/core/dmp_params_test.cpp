// DmpParamIssues and DmpModelProblem (core/dmp_params.cpp): every violated constraint named
// Ceres-style, models whose derived fields disagree with their parameters rejected with the
// key they concern.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/dmp.hpp"
#include "core/scenario.hpp"
#include "dmp_synthetic_demos.hpp"

namespace valvesim {
namespace {

using ::testing::HasSubstr;
using testing::SyntheticDemos;

TEST(DmpParams, InvalidParametersAreNamedCeresStyle) {
  DmpParams p;
  p.num_basis = 0;
  p.kp_min = 70.0;
  const auto issues = DmpParamIssues(p);
  ASSERT_EQ(issues.size(), 2u);
  EXPECT_EQ(issues[0].field, "num_basis");
  EXPECT_EQ(issues[0].message, "`dmp.num_basis >= 2`, got 0");
  EXPECT_EQ(issues[1].field, "kp_max");
  EXPECT_EQ(issues[1].message, "`dmp.kp_min <= dmp.kp_max`, got 70 > 65");
  try {
    LearnDmp(SyntheticDemos(), p);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("`dmp.num_basis >= 2`, got 0"));
  }
  // The scenario's cross-field check reports them under /dmp.
  Scenario s;
  s.dmp.smoothing_points = 4;
  s.demonstrations.pilot_count = 0;
  const auto scenario_issues = ValidateScenario(s);
  ASSERT_EQ(scenario_issues.size(), 2u);
  EXPECT_EQ(scenario_issues[0].path, "/dmp/smoothing_points");
  EXPECT_EQ(scenario_issues[0].message, "`dmp.smoothing_points >= 1` and odd, got 4");
  EXPECT_EQ(scenario_issues[1].path, "/demonstrations/pilot_count");
  // With a saved model, no demonstrations are needed.
  s = Scenario{};
  s.demonstrations.pilot_count = 0;
  s.dmp.model = "model.json";
  EXPECT_TRUE(ValidateScenario(s).empty());
}

TEST(DmpParams, CountsAreBoundedAndTheIntegrationMustBeStable) {
  DmpParams p;
  p.num_basis = 501;
  p.num_samples = 20001;
  auto issues = DmpParamIssues(p);
  ASSERT_EQ(issues.size(), 2u);
  EXPECT_EQ(issues[0].message, "`dmp.num_basis <= 500`, got 501");
  EXPECT_EQ(issues[1].message, "`dmp.num_samples <= 20000`, got 20001");
  p = DmpParams{};
  p.kp_max = 1e4;  // sqrt = 100 1/s: a 10 ms substep would be unstable
  issues = DmpParamIssues(p);
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_EQ(issues[0].field, "max_substep_s");
  EXPECT_EQ(issues[0].message,
            "`dmp.max_substep_s <= 0.5 / sqrt(dmp.kp_max)` (a stable integration of the "
            "stiffest attractor), got 0.01 with kp_max 10000");
  p.max_substep_s = 0.005;
  EXPECT_TRUE(DmpParamIssues(p).empty());
  p = DmpParams{};
  p.stiffness = "scalar";
  p.kp = 1e4;
  p.kp_max = 2e4;          // with scalar stiffness kp counts
  p.kv_mode = "critical";  // kv = 200 1/s
  issues = DmpParamIssues(p);
  ASSERT_EQ(issues.size(), 2u);
  EXPECT_THAT(issues[0].message, HasSubstr("`dmp.max_substep_s <= 0.5 / sqrt(dmp.kp)`"));
  EXPECT_EQ(issues[1].message,
            "`dmp.max_substep_s <= 0.5 / kv` (a stable integration), got 0.01 with kv 200");
  p = DmpParams{};
  p.basis_width = 0.0;
  p.ridge = -1.0;
  p.post_end_tolerance = 0.0;
  p.max_condition_number = 0.5;
  issues = DmpParamIssues(p);
  ASSERT_EQ(issues.size(), 4u);
  EXPECT_EQ(issues[0].message, "`dmp.basis_width > 0`, got 0");
  EXPECT_EQ(issues[1].message, "`dmp.ridge >= 0`, got -1");
  EXPECT_EQ(issues[2].message, "`dmp.max_condition_number >= 1`, got 0.5");
  EXPECT_EQ(issues[3].message, "`dmp.post_end_tolerance > 0`, got 0");
}

// A model (say, edited by hand) whose derived fields disagree with its parameters is
// refused, naming the field.
TEST(DmpParams, InconsistentModelsNameTheField) {
  const DmpModel good = LearnDmp(SyntheticDemos(), DmpParams{});
  EXPECT_EQ(DmpModelProblem(good), "");
  std::string field;
  DmpModel m = good;
  m.centers_s[3] += 0.01;
  EXPECT_THAT(DmpModelProblem(m, &field), HasSubstr("centers_s must be i duration_s / (K - 1)"));
  EXPECT_EQ(field, "centers_s/3");
  m = good;
  m.variance_s2 *= 2.0;
  EXPECT_THAT(DmpModelProblem(m, &field), HasSubstr("variance_s2 must be"));
  EXPECT_EQ(field, "variance_s2");
  m = good;
  m.kv = 7.0;
  EXPECT_EQ(DmpModelProblem(m, &field), "kv must be 5 (params/kv, params/kv_mode), got 7");
  EXPECT_EQ(field, "kv");
  m = good;
  m.stiffness[4] *= 2.0;  // eigenvalues up to 130, above kp_max
  EXPECT_THAT(DmpModelProblem(m, &field), HasSubstr("stiffness 4 has eigenvalues in ["));
  EXPECT_EQ(field, "stiffness/4");
  m = good;
  m.mean_pose.pop_back();
  EXPECT_EQ(DmpModelProblem(m, &field), "needs params/num_samples (500) mean poses, got 499");
  m = good;
  m.duration_s *= 1.01;
  EXPECT_THAT(DmpModelProblem(m, &field), HasSubstr("centers_s must be"));
  m = good;
  m.attractors[2][1] = std::nan("");
  EXPECT_EQ(DmpModelProblem(m, &field), "attractor 2 is not finite");
  EXPECT_EQ(field, "attractors/2");
  m = good;
  m.params.num_basis = 29;
  EXPECT_EQ(DmpModelProblem(m, &field), "needs params/num_basis (29) Gaussians, got 30");
}

}  // namespace
}  // namespace valvesim
