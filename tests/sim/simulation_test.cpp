// The loop itself: stage order and periods, determinism, and the episode's summary.
#include "sim/simulation.hpp"

#include <gtest/gtest.h>

#include <utility>
#include <vector>

namespace valvesim {
namespace {

struct Recorder final : StageListener {
  std::vector<std::pair<Stage, std::int64_t>> calls;
  void OnStage(Stage stage, std::int64_t step) override { calls.emplace_back(stage, step); }
};

Scenario ShortScenario() {
  Scenario s;
  s.sim.duration_s = 0.5;
  s.camera.mode = "model";
  s.camera.rate_hz = 10;
  s.sim.control_rate_hz = 20;
  s.sim.log_rate_hz = 10;
  return s;
}

TEST(Simulation, StagesRunInTheFixedOrderAtTheirPeriods) {
  const Scenario s = ShortScenario();
  Recorder recorder;
  Simulation sim(s, EpisodeSpec{}, {.stage_listener = &recorder});
  sim.Run();
  const Schedule schedule(s);
  std::vector<std::pair<Stage, std::int64_t>> expected;
  for (std::int64_t n = 0; n < 500; ++n) {
    for (int i = 0; i < kNumStages; ++i) {
      const Stage stage = static_cast<Stage>(i);
      if (schedule.Due(stage, n)) expected.emplace_back(stage, n);
    }
  }
  ASSERT_EQ(recorder.calls.size(), expected.size());
  EXPECT_EQ(recorder.calls, expected);
  int camera_ticks = 0;
  for (const auto& [stage, step] : recorder.calls) camera_ticks += stage == Stage::kCamera;
  EXPECT_EQ(camera_ticks, 5);  // 0.5 s at 10 Hz
}

TEST(Simulation, SteppingTwiceFromTheSameStartIsBitIdentical) {
  const Scenario s = ShortScenario();
  Simulation a(s, EpisodeSpec{}, {});
  Simulation b(s, EpisodeSpec{}, {});
  for (bool more = true; more;) {
    more = a.Step();
    ASSERT_EQ(more, b.Step());
    ASSERT_EQ(a.world().vehicle().X_WB.matrix(), b.world().vehicle().X_WB.matrix());
    ASSERT_EQ(a.navigator().ekf().p_WB_W(), b.navigator().ekf().p_WB_W());
  }
  EXPECT_EQ(a.step_index(), b.step_index());
}

TEST(Simulation, APassiveEpisodeEndsAtItsDurationWithNavigationMetrics) {
  const Scenario s = ShortScenario();
  Simulation sim(s, EpisodeSpec{}, {});
  const RunSummary& summary = sim.Run();
  EXPECT_EQ(summary.outcome, "timeout");
  EXPECT_FALSE(summary.success);
  EXPECT_DOUBLE_EQ(summary.sim_time_s, 0.5);
  EXPECT_EQ(summary.physics_steps, 500);
  EXPECT_EQ(summary.camera_frames, 5);
  ASSERT_TRUE(summary.nav_position_rms_m.has_value());
  EXPECT_LT(*summary.nav_position_rms_m, 0.05);
  EXPECT_FALSE(summary.time_to_grasp_s.has_value());
}

TEST(Simulation, ReproductionWithoutAModelOrRenderingWithoutVisionIsRefused) {
  Scenario s = ShortScenario();
  EXPECT_THROW(Simulation(s, {.mode = EpisodeSpec::Mode::kReproduce}, {}), std::invalid_argument);
  s.camera.mode = "render";
  EXPECT_THROW(Simulation(s, {.mode = EpisodeSpec::Mode::kDemonstrate}, {}), std::invalid_argument);
}

}  // namespace
}  // namespace valvesim
