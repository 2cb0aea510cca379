#include "sim/schedule.hpp"

#include <gtest/gtest.h>

namespace valvesim {
namespace {

TEST(Schedule, PeriodsAreWholeStepsOfTheRates) {
  Scenario s;
  s.sim.physics_dt_s = 0.001;
  s.sim.control_rate_hz = 20;
  s.sim.log_rate_hz = 10;
  s.camera.rate_hz = 5;
  const Schedule schedule(s);
  EXPECT_EQ(schedule.period(Stage::kPhysics), 1);
  EXPECT_EQ(schedule.period(Stage::kHydrodynamics), 1);
  EXPECT_EQ(schedule.period(Stage::kCamera), 200);
  EXPECT_EQ(schedule.period(Stage::kControl), 50);
  EXPECT_EQ(schedule.period(Stage::kTask), 50);
  EXPECT_EQ(schedule.period(Stage::kMetrics), 1);  // running metrics and the outcome every step
  EXPECT_EQ(schedule.log_period(), 100);           // a row every 100
  EXPECT_TRUE(schedule.RowDue(200));
  EXPECT_FALSE(schedule.RowDue(250));
}

TEST(Schedule, AStageRunsOnStepsThatAreMultiplesOfItsPeriod) {
  Scenario s;
  s.camera.rate_hz = 10;
  const Schedule schedule(s);
  int runs = 0;
  for (std::int64_t n = 0; n < 1000; ++n) runs += schedule.Due(Stage::kCamera, n);
  EXPECT_EQ(runs, 10);
  EXPECT_TRUE(schedule.Due(Stage::kCamera, 0));
  EXPECT_FALSE(schedule.Due(Stage::kCamera, 1));
  EXPECT_TRUE(schedule.Due(Stage::kCamera, 100));
}

TEST(Schedule, StageNamesFollowTheLoopOrder) {
  const char* expected[] = {"sensors", "camera",        "navigation",    "task",   "control",
                            "metrics", "perturbations", "hydrodynamics", "physics"};
  for (int i = 0; i < kNumStages; ++i) EXPECT_STREQ(StageName(static_cast<Stage>(i)), expected[i]);
}

TEST(Schedule, RatesThatDoNotDivideThePhysicsRateAreRejectedAtValidation) {
  Scenario s;
  s.camera.rate_hz = 3;  // 333.33 steps
  const auto issues = ValidateScenario(s);
  ASSERT_FALSE(issues.empty());
  EXPECT_EQ(issues[0].path, "/camera/rate_hz");
}

}  // namespace
}  // namespace valvesim
