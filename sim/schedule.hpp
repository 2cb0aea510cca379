#pragma once
// The loop's fixed order of stages (docs/architecture.md, "The loop and its record") and their
// periods in physics steps. A stage runs on step n when n % period == 0; stages due on the same
// step run in enum order, each reading and writing the step's record (sim/step_record.hpp).
#include <array>
#include <cstdint>

#include "core/scenario.hpp"

namespace valvesim {

enum class Stage : int {
  // On the state at t_n = n * physics_dt_s (the initial state on step 0):
  kSensors = 0,  // IMU, DVL, depth samples (each at its own rate inside)
  kCamera,       // a frame: render + vision, or the detection model
  kNavigation,   // EKF predict and updates -> the estimate
  kTask,         // the intervention's state machine (DMP, hierarchical controller) -> a command
  kControl,      // the command to the actuators: joint targets, gripper, velocity PID
  kMetrics,      // RunMetrics: running metrics, the outcome; a trajectory row at the log rate
  // Then the step from t_n to t_(n+1):
  kPerturbations,  // scheduled pushes and the water current
  kHydrodynamics,  // buoyancy, damping, added mass, thrusters
  kPhysics,        // the Bullet step
};
inline constexpr int kNumStages = 9;

const char* StageName(Stage stage);

class Schedule {
 public:
  explicit Schedule(const Scenario& scenario);
  std::int64_t period(Stage stage) const { return period_[static_cast<int>(stage)]; }
  bool Due(Stage stage, std::int64_t step) const { return step % period(stage) == 0; }
  /// Steps between trajectory rows (the metrics stage itself runs every step).
  std::int64_t log_period() const { return log_period_; }
  bool RowDue(std::int64_t step) const { return step % log_period_ == 0; }

 private:
  std::array<std::int64_t, kNumStages> period_{};
  std::int64_t log_period_ = 1;
};

}  // namespace valvesim
