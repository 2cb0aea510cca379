// The loop itself: stage order and periods, determinism, and the episode's summary.
#include "sim/simulation.hpp"

#include <gtest/gtest.h>

#include <algorithm>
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
  for (std::int64_t n = 0; n <= 500; ++n) {
    for (int i = 0; i < kNumStages; ++i) {
      const Stage stage = static_cast<Stage>(i);
      if (schedule.Due(stage, n)) expected.emplace_back(stage, n);
      // Step 500 is the state at 0.5 s: sensed, estimated, commanded and logged, then the run
      // ends at the metrics stage, without a step beyond.
      if (n == 500 && stage == Stage::kMetrics) break;
    }
  }
  ASSERT_EQ(recorder.calls.size(), expected.size());
  EXPECT_EQ(recorder.calls, expected);
  int camera_ticks = 0;
  for (const auto& [stage, step] : recorder.calls) camera_ticks += stage == Stage::kCamera;
  EXPECT_EQ(camera_ticks, 6);  // 0, 0.1, ..., 0.5 s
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
  EXPECT_EQ(summary.camera_frames, 6);  // 0, 0.1, ..., 0.5 s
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
  for (bool more = true; more;) {
    more = sim.Step();
    const StepRecord& record = sim.record();
    if (!record.camera) continue;  // not a camera tick
    const double t = record.t_s;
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
  EXPECT_EQ(sim.summary().camera_frames, 61);  // occluded ticks are frames without a detection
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
  for (const Event& e : log.events) {  // lost to the occlusion, and it says so
    if (e.type != "detection_lost") continue;
    ASSERT_EQ(e.data.size(), 1u);
    EXPECT_EQ(std::get<std::string>(e.data[0].second),
              "the camera's view was occluded (camera_occlusions)");
  }
}

struct RowLog final : RunObserver {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  void OnColumns(const std::vector<std::string>& c) override { columns = c; }
  void OnRow(std::span<const double> row) override { rows.emplace_back(row.begin(), row.end()); }
  void OnEvent(const Event&) override {}
  double At(std::size_t row, const std::string& column) const {
    const auto it = std::find(columns.begin(), columns.end(), column);
    return rows.at(row).at(static_cast<std::size_t>(it - columns.begin()));
  }
};

// Rows are stamped with the time of the state they hold: the first is the initial state, and an
// impulse scheduled at 1.000 s is in the state after the step from 1.000 s, the row stamped
// 1.001 s, not in the row stamped 1.000 s.
TEST(Simulation, TheFirstRowIsTheInitialStateAndAPushShowsInTheRowAfterIt) {
  Scenario s = ShortScenario();
  s.sim.duration_s = 1.01;
  s.sim.log_rate_hz = 1000.0;
  s.perturbations.push_back(
      {.type = "impulse", .start_s = 1.0, .impulse_Ns = Vec3(30.0, 0.0, 0.0), .frame = "world"});
  RowLog log;
  Simulation sim(s, EpisodeSpec{}, {.observer = &log});
  sim.Run();
  ASSERT_EQ(log.rows.size(), 1011u);  // 0, 0.001, ..., 1.010 s
  EXPECT_EQ(log.At(0, "t_s"), 0.0);
  const World initial(s);
  EXPECT_EQ(log.At(0, "x_WB_m"), initial.vehicle().X_WB.translation().x());
  EXPECT_EQ(log.At(0, "z_WB_m"), initial.vehicle().X_WB.translation().z());
  EXPECT_EQ(log.At(0, "u_B_m_s"), 0.0);
  EXPECT_DOUBLE_EQ(log.At(1000, "t_s"), 1.0);
  EXPECT_DOUBLE_EQ(log.At(1001, "t_s"), 1.001);
  // Hovering, the vehicle drifts by well under a mm/s; the push gives it about 30 N s over the
  // ~153 kg of vehicle and added mass in surge.
  EXPECT_LT(std::abs(log.At(1000, "u_B_m_s")), 0.005);
  EXPECT_GT(log.At(1001, "u_B_m_s"), 0.1);
  EXPECT_DOUBLE_EQ(log.At(log.rows.size() - 1, "t_s"), sim.summary().sim_time_s);
}

TEST(Simulation, ReproductionWithoutAModelOrRenderingWithoutVisionIsRefused) {
  Scenario s = ShortScenario();
  EXPECT_THROW(Simulation(s, {.mode = EpisodeSpec::Mode::kReproduce}, {}), std::invalid_argument);
  s.camera.mode = "render";
  EXPECT_THROW(Simulation(s, {.mode = EpisodeSpec::Mode::kDemonstrate}, {}), std::invalid_argument);
}

}  // namespace
}  // namespace valvesim
