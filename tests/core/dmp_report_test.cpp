// The learning report and its checks (core/dmp_report.cpp): its numbers against independent
// measures, and the refusals it makes, with their causes.
#include "core/dmp_report.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/dmp.hpp"
#include "dmp_synthetic_demos.hpp"
#include "dmp_task_demos.hpp"
#include "dmp_test_metrics.hpp"

namespace valvesim {
namespace {

using ::testing::HasSubstr;
using testing::SyntheticDemoOptions;
using testing::SyntheticDemos;

TEST(DmpReport, NumbersAgreeWithIndependentMeasures) {
  const auto demos = testing::PoseTaskDemos(testing::PoseTasks()[0]);
  DmpParams p;
  p.orientation = "quaternion";
  const DmpModel model = LearnDmp(demos, p);
  const double dt = 0.05, T = model.duration_s;
  const DmpReport r = ReportOnDmp(model, dt);
  const auto raw = testing::MeasureAgainstDemos(model, demos, dt, T);
  EXPECT_EQ(r.dt_s, dt);
  // Size: the bounding box of the mean poses; the raw mean's is nearly the same.
  Vec3 lo = model.mean_pose[0].head<3>(), hi = lo;
  for (const Vec6& x : model.mean_pose) {
    lo = lo.cwiseMin(x.head<3>());
    hi = hi.cwiseMax(x.head<3>());
  }
  EXPECT_DOUBLE_EQ(r.size_m, (hi - lo).norm());
  EXPECT_NEAR(r.size_m, raw.size_m, 1e-3 * raw.size_m);
  EXPECT_NEAR(r.size_deg, raw.size_deg, 0.1);
  EXPECT_GT(r.size_deg, 100.0);  // the pour turns by ~110 deg
  // The same rollout: the goal's position is the raw mean end, so end and after-T agree.
  EXPECT_NEAR(r.end_error_m, raw.end_m, 1e-12);
  EXPECT_NEAR(r.post_end_deviation_m, raw.post_m, 1e-12);
  EXPECT_NEAR(r.end_error_deg, raw.end_deg, 0.01);
  EXPECT_NEAR(r.post_end_deviation_deg, raw.post_deg, 0.01);
  // The fit is against the resampled mean, the raw one against the raw mean: close.
  EXPECT_NEAR(r.fit_rms_m, raw.rms_m, 0.05 * raw.rms_m + 1e-5);
  EXPECT_NEAR(r.fit_rms_deg, raw.rms_deg, 0.05 * raw.rms_deg + 0.01);
  const double per_axis = std::sqrt(r.fit_rms[0] * r.fit_rms[0] + r.fit_rms[1] * r.fit_rms[1] +
                                    r.fit_rms[2] * r.fit_rms[2]);
  EXPECT_NEAR(per_axis, r.fit_rms_m, 1e-12);
  EXPECT_LE(r.fit_rms_m, r.fit_max_m);
  // Attractors: straight from the model.
  double far_m = 0.0, far_rad = 0.0;
  for (const Vec6& mu : model.attractors) {
    far_m = std::max(far_m, (mu.head<3>() - model.goal.head<3>()).norm());
    far_rad = std::max(far_rad, mu.tail<3>().norm());
  }
  EXPECT_EQ(r.max_attractor_distance_m, far_m);
  EXPECT_NEAR(r.max_attractor_distance_deg, RadToDeg(far_rad), 1e-9);
  EXPECT_GT(r.post_end_worst_t_s, T);
  EXPECT_LE(r.post_end_worst_t_s, 2.0 * T + dt);
  EXPECT_EQ(DmpReportProblem(model, r), "");
}

TEST(DmpReport, RefusesAnIllConditionedBasisNamingTheWidth) {
  DmpParams p;
  p.basis_width = 2.7;
  const DmpModel model = LearnDmp(SyntheticDemos(), p);
  const DmpReport r = ReportOnDmp(model, 0.05);
  EXPECT_GT(r.condition_number, 1e10);
  const std::string problem = DmpReportProblem(model, r);
  EXPECT_THAT(problem, HasSubstr("the Gaussian basis is ill-conditioned: condition number "));
  EXPECT_THAT(problem, HasSubstr("> dmp.max_condition_number (1e+06)"));
  EXPECT_THAT(problem, HasSubstr("lower dmp.basis_width (now 2.7 centre spacings"));
}

// Demonstrations cut off while still moving: the reproduction arrives at the goal at speed
// and overshoots it after T; the report says so and what to change.
TEST(DmpReport, RefusesAReproductionThatLeavesTheGoalAfterT) {
  SyntheticDemoOptions o;
  o.mean_duration_s = 3.0;  // cut at 60%: T = 1.9 s, ending at ~0.3 m/s
  o.duration_spread_s = 0.3;
  auto demos = SyntheticDemos(o);
  for (auto& d : demos) {
    const std::size_t keep = d.size() * 6 / 10;
    d.t_s.resize(keep);
    d.p_VE_V_m.resize(keep);
    d.rpy_VE_rad.resize(keep);
  }
  const DmpModel model = LearnDmp(demos, DmpParams{});
  const DmpReport r = ReportOnDmp(model, 0.05);
  EXPECT_GT(r.end_speed_m_s, 0.01);
  EXPECT_GT(r.post_end_deviation_m, 0.05 * r.size_m);
  const std::string problem = DmpReportProblem(model, r);
  EXPECT_THAT(problem, HasSubstr("the reproduction does not stay at the goal after the "
                                 "demonstrations' duration T = "));
  EXPECT_THAT(problem, HasSubstr("it arrives at the end still moving"));
  EXPECT_THAT(problem, HasSubstr("dmp.kv_mode \"critical\""));
  // Critical damping, as the message suggests, brings the overshoot within the tolerance.
  DmpParams damped;
  damped.kv_mode = "critical";
  const DmpModel m2 = LearnDmp(demos, damped);
  const DmpReport r2 = ReportOnDmp(m2, 0.05);
  EXPECT_LT(r2.post_end_deviation_m, 0.5 * r.post_end_deviation_m);
  EXPECT_EQ(DmpReportProblem(m2, r2), "");
}

// A model edited by hand into nonsense (finite but huge attractors) is reported, not thrown.
TEST(DmpReport, ABlownUpRolloutIsReportedAsData) {
  DmpModel model = LearnDmp(SyntheticDemos(), DmpParams{});
  model.attractors[10] << 1e200, 1e200, 1e200, 0, 0, 0;
  ASSERT_EQ(DmpModelProblem(model), "");
  const DmpReport r = ReportOnDmp(model, 0.05);
  EXPECT_FALSE(r.fit_rms_m < 1.0);
  EXPECT_NE(DmpReportProblem(model, r), "");
  EXPECT_THROW(ReportOnDmp(model, 0.0), std::invalid_argument);
}

// The numbers do not depend on how the model was stepped beyond the report's own dt: the
// report is a function of the model and dt, so learn, run and rollout print the same.
TEST(DmpReport, IsAFunctionOfTheModelAndTheStep) {
  const DmpModel model = LearnDmp(SyntheticDemos(), DmpParams{});
  const DmpReport a = ReportOnDmp(model, 0.05);
  const DmpReport b = ReportOnDmp(model, 0.05);
  EXPECT_EQ(a.fit_rms, b.fit_rms);
  EXPECT_EQ(a.post_end_deviation_m, b.post_end_deviation_m);
  EXPECT_EQ(a.condition_number, b.condition_number);
  const DmpReport fine = ReportOnDmp(model, 0.01);
  EXPECT_EQ(fine.condition_number, a.condition_number);
  EXPECT_NEAR(fine.fit_rms_m, a.fit_rms_m, 0.2 * a.fit_rms_m);
}

}  // namespace
}  // namespace valvesim
