// The loop itself: stage order and periods, determinism, and the episode's summary.
#include "sim/simulation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <span>
#include <string>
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
  EXPECT_EQ(summary.outcome, "passive");
  EXPECT_TRUE(summary.success);
  EXPECT_DOUBLE_EQ(summary.sim_time_s, 0.5);
  EXPECT_EQ(summary.physics_steps, 500);
  EXPECT_EQ(summary.camera_frames, 5);
  ASSERT_TRUE(summary.nav_position_rms_m.has_value());
  EXPECT_LT(*summary.nav_position_rms_m, 0.05);
  EXPECT_FALSE(summary.time_to_grasp_s.has_value());
}

struct EventLog final : RunObserver {
  std::vector<Event> events;
  void OnColumns(const std::vector<std::string>&) override {}
  void OnRow(std::span<const double>) override {}
  void OnEvent(const Event& e) override { events.push_back(e); }
};

// A camera occlusion from 2 to 4 s in a 6 s hover in front of the panel (detection model): no
// detection in the window, frames still counted, the EKF keeps the valve and finds the panel
// again when the window ends.
TEST(Simulation, ACameraOcclusionBlanksDetectionsWhileNavigationCarriesTheValve) {
  Scenario s = ShortScenario();
  s.sim.duration_s = 6.0;
  s.camera_occlusions.push_back({.start_s = 2.0, .duration_s = 2.0});
  EventLog log;
  Simulation sim(s, EpisodeSpec{}, {.observer = &log});
  int detected_in_window = 0, detected_before = 0, detected_after = 0;
  double max_valve_error_m = 0.0;
  while (sim.Step()) {
    if ((sim.step_index() - 1) % 100 != 0) continue;  // just after a camera tick
    const double t = sim.time_s() - s.sim.physics_dt_s;
    if (t >= 2.0 && t < 4.0) {
      detected_in_window += sim.detected();
      const auto valve = sim.navigator().valve(s.task.valve_index);
      ASSERT_TRUE(valve.has_value()) << "the landmark stays in the map at t = " << t;
      const Vec3 error =
          valve->X_WV.translation() - sim.world().X_WV(s.task.valve_index).translation();
      max_valve_error_m = std::max(max_valve_error_m, error.norm());
    } else {
      (t < 2.0 ? detected_before : detected_after) += sim.detected();
    }
  }
  std::printf(
      "[ measured ] detections: %d before, %d in, %d after the occlusion; valve error "
      "in it up to %.4f m\n",
      detected_before, detected_in_window, detected_after, max_valve_error_m);
  EXPECT_EQ(detected_in_window, 0);
  EXPECT_GE(detected_before, 18);
  EXPECT_GE(detected_after, 18);
  EXPECT_LT(max_valve_error_m, 0.03);
  EXPECT_EQ(sim.summary().camera_frames, 60);  // occluded ticks are frames without a detection
  EXPECT_EQ(sim.summary().detections, detected_before + detected_after);
  // The occlusion's events, and navigation's lost / regained in and at the end of the window.
  const auto time_of = [&](const std::string& type) {
    for (const Event& e : log.events) {
      if (e.type == type) return e.t_s;
    }
    return -1.0;
  };
  EXPECT_DOUBLE_EQ(time_of("camera_occlusion_start"), 2.0);
  EXPECT_DOUBLE_EQ(time_of("camera_occlusion_end"), 4.0);
  EXPECT_GT(time_of("detection_lost"), 2.0);
  EXPECT_LT(time_of("detection_lost"), 4.0);
  EXPECT_GE(time_of("detection_regained"), 4.0);
  EXPECT_LT(time_of("detection_regained"), 4.3);
}

TEST(Simulation, ReproductionWithoutAModelOrRenderingWithoutVisionIsRefused) {
  Scenario s = ShortScenario();
  EXPECT_THROW(Simulation(s, {.mode = EpisodeSpec::Mode::kReproduce}, {}), std::invalid_argument);
  s.camera.mode = "render";
  EXPECT_THROW(Simulation(s, {.mode = EpisodeSpec::Mode::kDemonstrate}, {}), std::invalid_argument);
}

}  // namespace
}  // namespace valvesim
