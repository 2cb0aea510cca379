// The progress line of `valvesim run`: the episode's expected length and the ETA.
#include "app/progress.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace valvesim {
namespace {

using ::testing::HasSubstr;

TEST(Progress, TheExpectedLengthOfAReproductionIsTheReachGraspTurnAndRelease) {
  Scenario s;
  s.sim.duration_s = 120.0;
  s.task.grasp_settle_s = 0.5;
  s.task.turn_deg = -90.0;
  s.task.turn_rate_rad_s = 0.3;
  DmpModel model;
  model.duration_s = 48.0;
  const double turn_s = (kPi / 2.0) / 0.3;
  EXPECT_DOUBLE_EQ(ExpectedEpisodeSeconds(s, &model),
                   48.0 + 0.5 + turn_s + kGraspAndReleaseAllowance_s);
  s.sim.duration_s = 30.0;  // never beyond the time limit
  EXPECT_DOUBLE_EQ(ExpectedEpisodeSeconds(s, &model), 30.0);
}

TEST(Progress, APassiveEpisodeIsExpectedToRunItsDuration) {
  Scenario s;
  s.sim.duration_s = 42.0;
  EXPECT_DOUBLE_EQ(ExpectedEpisodeSeconds(s, nullptr), 42.0);
}

TEST(Progress, TheLineShowsTimePhaseAndTheEtaAtThePaceSoFar) {
  // 10 s simulated in 2 s wall: the 50 s left of the expected 60 take 10 s.
  EXPECT_EQ(ProgressLine(10.0, 60.0, 120.0, "reach", 2.0),
            "  t =   10.0 s of ~60.0 s  reach           ETA 0:10");
  // An hour and more.
  EXPECT_THAT(ProgressLine(1.0, 3601.0, 3601.0, "passive", 1.0), HasSubstr("ETA 1:00:00"));
  // Past the expected length: the bound to the time limit.
  EXPECT_THAT(ProgressLine(70.0, 60.0, 120.0, "grasp", 7.0), HasSubstr("grasp"));
  EXPECT_THAT(ProgressLine(70.0, 60.0, 120.0, "grasp", 7.0), HasSubstr("ETA <= 0:05"));
  EXPECT_THAT(ProgressLine(0.0, 60.0, 120.0, "start", 0.0), HasSubstr("ETA -"));
}

}  // namespace
}  // namespace valvesim
