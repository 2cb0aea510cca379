#include "sim/simulation.hpp"

#include <algorithm>
#include <cmath>

namespace valvesim {
namespace {

// One column of trajectory.csv: its name (unit in the name) and how to read it.
struct Column {
  const char* name;
  double (*get)(const Simulation& sim);
};

const VehicleState Vehicle(const Simulation& sim) { return sim.world().vehicle(); }
Vec3 Rpy(const Simulation& sim) { return RpyFromRotation(Vehicle(sim).X_WB.linear()); }
Vec3 BodyVelocity(const Simulation& sim) {
  const VehicleState v = Vehicle(sim);
  return v.X_WB.linear().transpose() * v.v_WB_W;
}

const std::vector<Column>& ColumnTable() {
  static const std::vector<Column> kColumns = {
      {"t_s", [](const Simulation& s) { return s.time_s(); }},
      {"x_WB_m", [](const Simulation& s) { return Vehicle(s).X_WB.translation().x(); }},
      {"y_WB_m", [](const Simulation& s) { return Vehicle(s).X_WB.translation().y(); }},
      {"z_WB_m", [](const Simulation& s) { return Vehicle(s).X_WB.translation().z(); }},
      {"roll_WB_rad", [](const Simulation& s) { return Rpy(s).x(); }},
      {"pitch_WB_rad", [](const Simulation& s) { return Rpy(s).y(); }},
      {"yaw_WB_rad", [](const Simulation& s) { return Rpy(s).z(); }},
      {"u_B_m_s", [](const Simulation& s) { return BodyVelocity(s).x(); }},
      {"v_B_m_s", [](const Simulation& s) { return BodyVelocity(s).y(); }},
      {"w_B_m_s", [](const Simulation& s) { return BodyVelocity(s).z(); }},
      {"q_slew_rad", [](const Simulation& s) { return s.world().joint_angles()[0]; }},
      {"q_elevation_rad", [](const Simulation& s) { return s.world().joint_angles()[1]; }},
      {"q_elbow_rad", [](const Simulation& s) { return s.world().joint_angles()[2]; }},
      {"q_roll_rad", [](const Simulation& s) { return s.world().joint_angles()[3]; }},
      {"valve_angle_rad",
       [](const Simulation& s) { return s.world().valve_angle_rad(s.scenario().task.valve_index); }},
  };
  return kColumns;
}

}  // namespace

Simulation::Simulation(const Scenario& scenario, SimulationHooks hooks)
    : scenario_(scenario), hooks_(hooks), schedule_(scenario), world_(scenario) {
  summary_.seed = scenario.seed;
  end_step_ = static_cast<std::int64_t>(std::llround(scenario.sim.duration_s / scenario.sim.physics_dt_s));
  p_WB_start_ = world_.vehicle().X_WB.translation();
  summary_.vehicle_excursion_m = 0.0;
  summary_.max_contact_impulse_Ns = 0.0;
  for (const Column& c : ColumnTable()) columns_.emplace_back(c.name);
  for (const ThrusterParams& t : scenario.vehicle.thrusters) columns_.push_back("thrust_" + t.name + "_N");
  row_.resize(columns_.size());
  events_.reserve(64);
  if (hooks_.observer) hooks_.observer->OnColumns(columns_);
}

void Simulation::RunStage(Stage stage) {
  switch (stage) {
    case Stage::kPerturbations:
      world_.ApplyPerturbations();
      break;
    case Stage::kHydrodynamics:
      world_.ApplyHydrodynamics();
      break;
    case Stage::kPhysics:
      world_.StepPhysics();
      break;
    case Stage::kSensors:
    case Stage::kCamera:
    case Stage::kNavigation:
    case Stage::kControl:
    case Stage::kTask:
      break;
    case Stage::kMetrics:
      LogRow();
      break;
  }
}

bool Simulation::Step() {
  if (finished_) return false;
  for (int i = 0; i < kNumStages; ++i) {
    const Stage stage = static_cast<Stage>(i);
    if (!schedule_.Due(stage, step_)) continue;
    if (hooks_.clock) {
      const double t0 = hooks_.clock->Seconds();
      RunStage(stage);
      stage_seconds_[static_cast<std::size_t>(i)] += hooks_.clock->Seconds() - t0;
    } else {
      RunStage(stage);
    }
  }
  ++step_;
  world_.DrainEvents(&events_);
  if (hooks_.observer) {
    for (const Event& e : events_) hooks_.observer->OnEvent(e);
  }
  events_.clear();
  summary_.max_contact_impulse_Ns = world_.contact_stats().max_impulse_Ns;
  summary_.physics_steps = step_;
  summary_.sim_time_s = time_s();
  const double excursion = (world_.vehicle().X_WB.translation() - p_WB_start_).norm();
  summary_.vehicle_excursion_m = std::max(*summary_.vehicle_excursion_m, excursion);
  if (!std::isfinite(excursion)) {
    Finish(false, "numerical_failure", "the vehicle state became non-finite");
  } else if (step_ >= end_step_) {
    Finish(false, "timeout", "the run reached sim.duration_s without completing the task");
  }
  return !finished_;
}

const RunSummary& Simulation::Run() {
  while (Step()) {
  }
  return summary_;
}

SceneState Simulation::scene_state() const { return world_.scene_state(); }

void Simulation::LogRow() {
  if (!hooks_.observer) return;
  const auto& table = ColumnTable();
  for (std::size_t i = 0; i < table.size(); ++i) row_[i] = table[i].get(*this);
  const std::span<const double> thrusts = world_.thrusts_N();
  for (std::size_t i = 0; i < thrusts.size(); ++i) row_[table.size() + i] = thrusts[i];
  hooks_.observer->OnRow(row_);
}

void Simulation::Finish(bool success, std::string outcome, std::string reason) {
  finished_ = true;
  summary_.success = success;
  summary_.outcome = std::move(outcome);
  summary_.reason = std::move(reason);
  if (hooks_.observer) {
    hooks_.observer->OnEvent({time_s(), "run_end", {{"outcome", summary_.outcome}}});
  }
}

}  // namespace valvesim
