#pragma once
// The fixed-step loop (docs/architecture.md, "The loop"): owns time and runs, on every physics
// step, the stages due on it in the fixed order of sim/schedule.hpp:
//   perturbations -> hydrodynamics -> physics      World (Bullet)
//   sensors                                          IMU, DVL, depth samples of the truth
//   camera                                           Perception -> panel detection
//   navigation                                       EKF-SLAM (Navigator)
//   control                                          Intervention -> joints, gripper; velocity
//                                                    PID -> thruster allocation
//   task                                             outcome checks (done, failed, collision)
//   metrics                                          a trajectory row
// It reports rows and events to an observer and fills the run summary. Deterministic: no clock,
// no global state; the optional WallClock only measures per-stage cost.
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

#include "core/dmp.hpp"
#include "core/ekf_slam.hpp"
#include "core/intervention.hpp"
#include "core/keep_out.hpp"
#include "core/scenario.hpp"
#include "core/scene.hpp"
#include "core/velocity_controller.hpp"
#include "sim/perception.hpp"
#include "sim/run_observer.hpp"
#include "sim/run_summary.hpp"
#include "sim/schedule.hpp"
#include "sim/sensors.hpp"
#include "sim/world.hpp"

namespace valvesim {

struct EpisodeSpec {
  enum class Mode { kPassive, kReproduce, kDemonstrate };
  Mode mode = Mode::kPassive;
  const DmpModel* model = nullptr;  // kReproduce: must outlive the Simulation's constructor
  int demo_index = 0;               // kDemonstrate: which demonstration (its pilot stream)
  // kReproduce, kDemonstrate: a controller of one's own in place of the hierarchical one
  // (core/end_effector_controller.hpp); null: the hierarchical controller. Must outlive the
  // Simulation.
  EndEffectorController* controller = nullptr;
};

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

  /// Runs one physics step and every stage due on it. Returns false once the run is over.
  bool Step();
  /// Steps until the run is over; returns the summary.
  const RunSummary& Run();

  const RunSummary& summary() const { return summary_; }
  const Scenario& scenario() const { return scenario_; }
  const World& world() const { return world_; }
  const Navigator& navigator() const { return navigator_; }
  const Intervention* intervention() const { return intervention_.get(); }
  const InterventionCommand* last_command() const { return last_command_; }
  bool finished() const { return finished_; }
  std::int64_t step_index() const { return step_; }
  double time_s() const { return static_cast<double>(step_) * scenario_.sim.physics_dt_s; }
  /// Wall seconds spent per stage (zeros without a clock).
  const std::array<double, kNumStages>& stage_seconds() const { return stage_seconds_; }
  /// What the camera sees now (true state), for the renderer.
  SceneState scene_state() const { return world_.scene_state(); }
  /// Vehicle pose estimate: EKF position with the IMU orientation.
  Pose3 X_WB_estimate() const;
  /// Whether the last camera tick produced a detection the filter accepted.
  bool detected() const { return detected_; }
  /// The trajectory columns (units in the names), the same for every row.
  const std::vector<std::string>& columns() const { return columns_; }

 private:
  void RunStage(Stage stage);
  void SampleSensors();
  void CameraTick();
  void NavigationTick();
  void ControlTick();
  void TaskTick();
  void LogRow();
  void Emit(Event event);
  // Least true clearance of the arm's joints and the hull to the panel face now, m.
  double FaceClearance_m() const;
  void UpdateRunningMetrics();
  void Finish(bool success, std::string outcome, std::string reason);
  void FillFinalMetrics();
  /// The target valve's turn since the latest grasp of it (true angle), deg; empty before one.
  std::optional<double> ValveTurnedSinceGraspDeg() const;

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
  const InterventionCommand* last_command_ = nullptr;

  SensorReadings readings_;
  PanelDetection detection_;
  bool camera_ticked_ = false;  // a camera tick happened this step (navigation consumes it)
  bool has_detection_ = false;  // ... and it produced a detection
  bool detected_ = false;
  double control_dt_s_ = 0.0;

  RunSummary summary_;
  std::int64_t step_ = 0;
  std::int64_t end_step_ = 0;
  bool finished_ = false;
  Vec3 p_WB_start_ = Vec3::Zero();
  std::vector<BodySphere> hull_B_;                  // the hull's spheres, for min_face_clearance_m
  std::optional<double> valve_angle_at_grasp_rad_;  // the target valve's, at the latest grasp
  bool was_grasped_ = false;
  double nav_error_sq_sum_ = 0.0;
  std::int64_t nav_error_count_ = 0;
  std::vector<double> reach_tau_s_;  // phase time and true p_VE during the DMP reach
  std::vector<Vec3> reach_p_VE_V_m_;
  std::vector<Event> events_;
  std::vector<std::string> columns_;
  std::vector<double> row_;
  std::array<double, kNumStages> stage_seconds_{};
};

}  // namespace valvesim
