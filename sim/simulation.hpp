#pragma once
// The fixed-step loop (DESIGN.md, "The loop"): owns time, runs the due stages of every physics
// step in the fixed order of sim/schedule.hpp, reports rows and events to an observer and
// fills the run summary. Deterministic: no clock, no global state; the optional WallClock only
// measures per-stage cost.
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "core/scenario.hpp"
#include "core/scene.hpp"
#include "sim/run_observer.hpp"
#include "sim/run_summary.hpp"
#include "sim/schedule.hpp"
#include "sim/world.hpp"

namespace valvesim {

struct SimulationHooks {
  RunObserver* observer = nullptr;  // may be null
  WallClock* clock = nullptr;       // may be null: no per-stage timing
};

class Simulation {
 public:
  Simulation(const Scenario& scenario, SimulationHooks hooks);

  /// Runs one physics step and every stage due on it. Returns false once the run is over.
  bool Step();
  /// Steps until the run is over; returns the summary.
  const RunSummary& Run();

  const RunSummary& summary() const { return summary_; }
  const World& world() const { return world_; }
  World& world() { return world_; }
  const Scenario& scenario() const { return scenario_; }
  std::int64_t step_index() const { return step_; }
  double time_s() const { return static_cast<double>(step_) * scenario_.sim.physics_dt_s; }
  /// Wall seconds spent per stage (zeros without a clock).
  const std::array<double, kNumStages>& stage_seconds() const { return stage_seconds_; }

  /// What the camera would see now (true state), for the renderer.
  SceneState scene_state() const;

  /// The trajectory columns, with units in their names (thrust columns follow the scenario's
  /// thrusters: thrust_<name>_N).
  const std::vector<std::string>& columns() const { return columns_; }

 private:
  void RunStage(Stage stage);
  void LogRow();
  void Finish(bool success, std::string outcome, std::string reason);

  const Scenario& scenario_;
  SimulationHooks hooks_;
  Schedule schedule_;
  World world_;
  RunSummary summary_;
  std::int64_t step_ = 0;
  std::int64_t end_step_ = 0;
  bool finished_ = false;
  Vec3 p_WB_start_ = Vec3::Zero();
  std::vector<double> row_;
  std::vector<std::string> columns_;
  std::vector<Event> events_;  // world events of the step, forwarded to the observer
  std::array<double, kNumStages> stage_seconds_{};
};

}  // namespace valvesim
