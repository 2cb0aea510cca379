#include "sim/schedule.hpp"

namespace valvesim {

const char* StageName(Stage stage) {
  static constexpr std::array<const char*, kNumStages> kNames = {
      "sensors", "camera",        "navigation",    "task",   "control",
      "metrics", "perturbations", "hydrodynamics", "physics"};
  return kNames[static_cast<std::size_t>(stage)];
}

Schedule::Schedule(const Scenario& s) {
  const double dt = s.sim.physics_dt_s;
  period_.fill(1);
  period_[static_cast<int>(Stage::kCamera)] = StepsPerPeriod(dt, s.camera.rate_hz);
  period_[static_cast<int>(Stage::kControl)] = StepsPerPeriod(dt, s.sim.control_rate_hz);
  period_[static_cast<int>(Stage::kTask)] = StepsPerPeriod(dt, s.sim.control_rate_hz);
  log_period_ = StepsPerPeriod(dt, s.sim.log_rate_hz);
}

}  // namespace valvesim
