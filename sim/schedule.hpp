#pragma once
// The loop's fixed order of stages (docs/architecture.md, "The loop") and their periods in physics
// steps. A stage runs on step n when n % period == 0; stages due on the same step run in enum
// order.
#include <array>
#include <cstdint>

#include "core/scenario.hpp"

namespace valvesim {

enum class Stage : int {
  kPerturbations = 0,  // scheduled pushes and the water current
  kHydrodynamics,      // buoyancy, damping, added mass, thrusters
  kPhysics,            // the Bullet step
  kSensors,            // IMU, DVL, depth (each at its own rate inside)
  kCamera,             // render + vision
  kNavigation,         // EKF predict and updates
  kControl,            // DMP, hierarchical controller, velocity PID, allocation
  kTask,               // approach -> grasp -> turn -> done state machine
  kMetrics,            // a trajectory row
};
inline constexpr int kNumStages = 9;

const char* StageName(Stage stage);

class Schedule {
 public:
  explicit Schedule(const Scenario& scenario);
  std::int64_t period(Stage stage) const { return period_[static_cast<int>(stage)]; }
  bool Due(Stage stage, std::int64_t step) const { return step % period(stage) == 0; }

 private:
  std::array<std::int64_t, kNumStages> period_{};
};

}  // namespace valvesim
