#pragma once
// The fixed-step loop (docs/architecture.md, "The loop and its record"): owns time and runs, on
// every physics step n, the stages due on it in the fixed order of sim/schedule.hpp, each
// reading its inputs from and writing its outputs to the step's record (sim/step_record.hpp).
// On the state at t_n (on step 0 the initial state), stamped t_n:
//   sensors      IMU, DVL, depth samples of the truth                   -> readings
//   camera       Perception: render + vision, or the detection model    -> frame, detection
//   navigation   EKF-SLAM (Navigator) on the readings and the frame     -> estimate, valve
//   task         Intervention: state machine, DMP, hierarchical
//                controller on the estimate                              -> command
//   control      joint targets, gripper; velocity PID -> allocation     -> wrench
//   metrics      RunMetrics: running metrics, the verdict; a row at the log rate
// then, unless the metrics stage ended the run, the world steps from t_n to t_(n+1):
//   perturbations -> hydrodynamics -> physics                            World (Bullet)
// So the first row is the initial state, a push scheduled at t shows in the rows after t, and
// a run's final state is its last row. It reports rows and events to an observer.
// Deterministic: no clock, no global state; the optional WallClock only measures per-stage
// cost.
//
// An episode is one of: kReproduce (the learned DMP drives the reach, then grasp and turn),
// kDemonstrate (the seeded pilot teleoperates to the grasp; the recording is the
// demonstration), kPassive (no autonomy: physics, sensors and navigation only; it ends at
// sim.duration_s with the outcome "passive", a success, unless a collision or a numerical
// failure ends it first).
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "core/intervention.hpp"
#include "core/navigator.hpp"
#include "core/scenario.hpp"
#include "core/scene.hpp"
#include "core/velocity_controller.hpp"
#include "sim/episode.hpp"
#include "sim/perception.hpp"
#include "sim/run_metrics.hpp"
#include "sim/run_observer.hpp"
#include "sim/run_summary.hpp"
#include "sim/schedule.hpp"
#include "sim/sensors.hpp"
#include "sim/step_record.hpp"
#include "sim/world.hpp"

namespace valvesim {

struct SimulationHooks {
  RunObserver* observer = nullptr;  // may be null
  WallClock* clock = nullptr;       // may be null: no per-stage timing
  // The camera's perception. Null: camera.mode "model" builds ModelPerception; "off" has none;
  // "render" needs one (the app passes the vision pipeline), else the constructor throws, except
  // in a passive episode, which then runs without a camera.
  Perception* perception = nullptr;
  StageListener* stage_listener = nullptr;  // may be null
};

class Simulation {
 public:
  /// Throws std::invalid_argument when the episode cannot run (no model, "render" without a
  /// perception). The scenario must outlive the Simulation.
  Simulation(const Scenario& scenario, EpisodeSpec episode, SimulationHooks hooks);

  /// Runs the stages due on this step and, unless the run ends in one of them, the physics step
  /// to the next. Returns false once the run is over.
  bool Step();
  /// Steps until the run is over; returns the summary.
  const RunSummary& Run();

  const RunSummary& summary() const { return metrics_.summary(); }
  const Scenario& scenario() const { return scenario_; }
  const World& world() const { return world_; }
  const Navigator& navigator() const { return navigator_; }
  const Intervention* intervention() const { return intervention_.get(); }
  /// The record of the step being run (or, between Step calls, of the last one run).
  const StepRecord& record() const { return record_; }
  /// The latest command (null before the first task tick and in a passive episode).
  const InterventionCommand* last_command() const { return record_.command; }
  bool finished() const { return finished_; }
  std::int64_t step_index() const { return step_; }
  double time_s() const { return static_cast<double>(step_) * scenario_.sim.physics_dt_s; }
  /// Wall seconds spent per stage (zeros without a clock).
  const std::array<double, kNumStages>& stage_seconds() const { return stage_seconds_; }
  /// What the camera sees now (true state), for the renderer.
  SceneState scene_state() const { return world_.scene_state(); }
  /// Whether the latest camera frame gave a detection the filter took.
  bool detected() const { return record_.detected; }
  /// The trajectory columns (units in the names), the same for every row.
  const std::vector<std::string>& columns() const { return columns_; }

 private:
  void RunStage(Stage stage);
  void SensorStage();
  void CameraStage();
  void NavigationStage();
  void TaskStage();
  void ControlStage();
  void MetricsStage();
  // The navigation estimate into the record.
  void ReadEstimate();
  void EmitDetectionEvents(const CameraFrame& frame, const CameraTickResult& r);
  void EmitCommandEvents(const InterventionCommand& cmd, double valve_std_m);
  void LogRow();
  void Emit(Event event);

  const Scenario& scenario_;
  EpisodeSpec episode_;
  SimulationHooks hooks_;
  Schedule schedule_;
  World world_;
  Sensors sensors_;
  Navigator navigator_;
  std::unique_ptr<ModelPerception> own_perception_;
  Perception* perception_ = nullptr;
  std::unique_ptr<Intervention> intervention_;
  VelocityController velocity_controller_;
  RunMetrics metrics_;
  StepRecord record_;
  PanelDetection detection_;  // perception's output buffer
  double control_dt_s_ = 0.0;
  std::int64_t step_ = 0;
  bool finished_ = false;
  std::vector<Event> events_;
  std::vector<std::string> columns_;
  std::vector<double> row_;
  std::array<double, kNumStages> stage_seconds_{};
};

}  // namespace valvesim
