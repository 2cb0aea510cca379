#include "sim/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "sim/trajectory_columns.hpp"

namespace valvesim {
namespace {

GripperState ToGripperState(GripperPhase phase) {
  switch (phase) {
    case GripperPhase::kOpen:
      return GripperState::kOpen;
    case GripperPhase::kGrasped:
      return GripperState::kGrasped;
    case GripperPhase::kClosedEmpty:
      return GripperState::kClosedEmpty;
    case GripperPhase::kClosing:
    case GripperPhase::kOpening:
      return GripperState::kMoving;
  }
  return GripperState::kMoving;
}

std::unique_ptr<Intervention> MakeIntervention(const Scenario& s, const EpisodeSpec& e) {
  switch (e.mode) {
    case EpisodeSpec::Mode::kPassive:
      return nullptr;
    case EpisodeSpec::Mode::kReproduce:
      if (!e.model) throw std::invalid_argument("a reproduction episode needs a DMP model");
      return std::make_unique<Intervention>(s, *e.model, e.controller);
    case EpisodeSpec::Mode::kDemonstrate:
      return std::make_unique<Intervention>(s, e.demo_index, e.controller);
  }
  return nullptr;
}

}  // namespace

Simulation::Simulation(const Scenario& scenario, EpisodeSpec episode, SimulationHooks hooks)
    : scenario_(scenario),
      episode_(episode),
      hooks_(hooks),
      schedule_(scenario),
      world_(scenario),
      sensors_(scenario),
      navigator_(scenario),
      intervention_(MakeIntervention(scenario, episode)),
      velocity_controller_(scenario.vehicle_control.velocity, scenario.vehicle) {
  if (hooks_.perception) {
    perception_ = hooks_.perception;
  } else if (scenario.camera.mode == "model") {
    own_perception_ = std::make_unique<ModelPerception>(scenario);
    perception_ = own_perception_.get();
  } else if (scenario.camera.mode == "render" && episode.mode != EpisodeSpec::Mode::kPassive) {
    throw std::invalid_argument("camera.mode \"render\" needs the vision pipeline as perception");
  }
  summary_.seed = scenario.seed;
  summary_.vehicle_excursion_m = 0.0;
  summary_.max_contact_impulse_Ns = 0.0;
  end_step_ = std::llround(scenario.sim.duration_s / scenario.sim.physics_dt_s);
  control_dt_s_ = 1.0 / scenario.sim.control_rate_hz;
  const VehicleState truth = world_.vehicle();
  p_WB_start_ = truth.X_WB.translation();
  hull_B_ = HullEndSpheres_B(scenario.vehicle);
  summary_.min_face_clearance_m = FaceClearance_m();

  // Navigation starts from a noisy fix and the sensors' first samples (step 0).
  const InitialFix fix = sensors_.MakeInitialFix(0, truth);
  navigator_.Start(fix.t_s, fix.p_WB_W, fix.v_WB_W);
  sensors_.Sample(0, truth, &readings_);
  navigator_.OnSensors(readings_);

  if (episode.mode == EpisodeSpec::Mode::kReproduce) {
    const std::size_t ticks =
        static_cast<std::size_t>(scenario.sim.duration_s * scenario.sim.control_rate_hz) + 1;
    reach_tau_s_.reserve(ticks);
    reach_p_VE_V_m_.reserve(ticks);
  }
  events_.reserve(64);
  columns_ = TrajectoryColumns(*this);
  row_.resize(columns_.size());
  if (hooks_.observer) hooks_.observer->OnColumns(columns_);
}

Pose3 Simulation::X_WB_estimate() const {
  const Mat3 R_WB = navigator_.imu() ? navigator_.imu()->R_WB : Mat3::Identity();
  return MakePose(R_WB, navigator_.ekf().p_WB_W());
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
      SampleSensors();
      break;
    case Stage::kCamera:
      CameraTick();
      break;
    case Stage::kNavigation:
      NavigationTick();
      break;
    case Stage::kControl:
      ControlTick();
      break;
    case Stage::kTask:
      TaskTick();
      break;
    case Stage::kMetrics:
      LogRow();
      break;
  }
}

// The state after the physics stage of step n is the state at step n + 1: sensors and the
// camera stamp their samples with that time.
void Simulation::SampleSensors() { sensors_.Sample(step_ + 1, world_.vehicle(), &readings_); }

void Simulation::CameraTick() {
  camera_ticked_ = perception_ != nullptr;
  if (!perception_) return;
  ++summary_.camera_frames;
  if (world_.camera_occluded()) {  // no image reaches perception (scenario.camera_occlusions)
    has_detection_ = false;
    return;
  }
  std::optional<Pose3> prior_X_CP;
  if (const auto landmark = navigator_.ekf().landmark(0)) {
    const Pose3 X_WC = X_WB_estimate() * scenario_.camera.X_BC();
    prior_X_CP = X_WC.inverse() * landmark->X_WP();
  }
  has_detection_ = perception_->Observe(world_.scene_state(), prior_X_CP, &detection_);
}

void Simulation::NavigationTick() {
  navigator_.OnSensors(readings_);
  if (!camera_ticked_) return;
  camera_ticked_ = false;
  const double t_s = static_cast<double>(step_ + 1) * scenario_.sim.physics_dt_s;
  const CameraTickResult r = navigator_.OnCamera(t_s, has_detection_ ? &detection_ : nullptr);
  detected_ = r.update == UpdateResult::kAccepted || r.update == UpdateResult::kInitialized ||
              r.update == UpdateResult::kReacquired || r.update == UpdateResult::kReinitialized;
  if (detected_) ++summary_.detections;
  if (has_detection_ && r.update == UpdateResult::kRejected) {
    Emit({t_s, "detection_rejected", {{"mahalanobis_sq", navigator_.ekf().last_mahalanobis_sq()}}});
  }
  if (r.update == UpdateResult::kReinitialized) Emit({t_s, "landmark_reinitialized", {}});
  if (r.transition != DetectionTransition::kNone) {
    Event event{t_s, DetectionTransitionName(r.transition), {}};
    if (r.transition == DetectionTransition::kLost) {  // why the last frame gave nothing
      const std::string why = has_detection_ ? "the navigation filter rejected the detection"
                                             : perception_->MissReason();
      if (!why.empty()) event.data.emplace_back("reason", why);
    }
    Emit(std::move(event));
  }
}

void Simulation::ControlTick() {
  if (!intervention_) return;
  InterventionInputs in;
  in.t_s = time_s();
  in.X_WB = X_WB_estimate();
  if (const auto valve = navigator_.valve(scenario_.task.valve_index)) {
    in.X_WV = valve->X_WV;
    in.valve_relative_std_m = valve->relative_position_std_m;
  }
  in.q = world_.joint_angles();
  const GripperStatus& gripper = world_.gripper();
  in.gripper = ToGripperState(gripper.phase);
  if (gripper.has_check && !gripper.last_check.ok) in.grasp_failure = gripper.last_check.message;
  if (detected_) in.X_VE_seen = world_.X_WV(scenario_.task.valve_index).inverse() * world_.X_WE();

  const InterventionCommand& cmd = intervention_->Tick(in, control_dt_s_);
  last_command_ = &cmd;
  world_.SetJointTargets(cmd.q_target);
  if (cmd.gripper == GripperCommand::kClose) world_.CloseGripper();
  if (cmd.gripper == GripperCommand::kOpen) world_.OpenGripper();

  // Body-velocity PID on the estimated velocity (EKF, rotated into B) and the IMU yaw rate.
  Vec4 nu_meas = Vec4::Zero();
  nu_meas.head<3>() = in.X_WB.linear().transpose() * navigator_.ekf().v_WB_W();
  if (navigator_.imu()) nu_meas[3] = navigator_.imu()->w_WB_B.z();
  world_.RequestBodyWrench(velocity_controller_.Update(cmd.nu_B, nu_meas, control_dt_s_));

  if (cmd.phase_changed)
    Emit({in.t_s, "task_phase", {{"phase", std::string(TaskPhaseName(cmd.phase))}}});
  if (cmd.reach_paused_changed) {
    Emit({in.t_s,
          cmd.reach_paused ? "reach_paused" : "reach_resumed",
          {{"valve_std_m", in.valve_relative_std_m}}});
  }
  if (cmd.has_controller && cmd.controller.switched) {
    Event e{in.t_s,
            cmd.controller.ik_fallback ? "ik_fallback" : "control_level",
            {{"from", std::string(ControlLevelName(cmd.controller.previous_level))},
             {"to", std::string(ControlLevelName(cmd.controller.level))}}};
    if (cmd.controller.ik_fallback) {
      e.data.emplace_back("ik", std::string(IkVerdictName(cmd.controller.ik_verdict)));
      e.data.emplace_back("limiting_joint",
                          static_cast<std::int64_t>(cmd.controller.ik_limiting_joint));
    }
    Emit(std::move(e));
  }
  if (cmd.phase == TaskPhase::kReach && cmd.has_desired &&
      episode_.mode == EpisodeSpec::Mode::kReproduce) {
    reach_tau_s_.push_back(cmd.dmp_tau_s);
    reach_p_VE_V_m_.push_back(
        (world_.X_WV(scenario_.task.valve_index).inverse() * world_.X_WE()).translation());
  }
}

void Simulation::TaskTick() {
  if (world_.contact_stats().max_impulse_Ns > scenario_.task.collision_impulse_Ns) {
    Finish(false, "collision", "a contact impulse exceeded task.collision_impulse_Ns");
    return;
  }
  if (!intervention_ || !intervention_->finished()) return;
  if (intervention_->phase() == TaskPhase::kFailed) {
    Finish(false, intervention_->failure_outcome(), intervention_->failure_reason());
  } else if (episode_.mode == EpisodeSpec::Mode::kDemonstrate) {
    Finish(true, "demonstrated", "the pilot reached the grasp pose and the grasp held");
  } else {
    const double turned_deg = ValveTurnedSinceGraspDeg().value_or(0.0);
    if (std::abs(turned_deg - scenario_.task.turn_deg) <= scenario_.task.turn_tolerance_deg) {
      Finish(true, "turned", "the valve was grasped and turned by task.turn_deg");
    } else {
      char reason[160];
      std::snprintf(reason, sizeof reason,
                    "the valve was released %.1f deg from its angle at the grasp, outside "
                    "task.turn_deg +- task.turn_tolerance_deg",
                    turned_deg);
      Finish(false, "turn_failed", reason);
    }
  }
}

void Simulation::Emit(Event event) { events_.push_back(std::move(event)); }

bool Simulation::Step() {
  if (finished_) return false;
  for (int i = 0; i < kNumStages; ++i) {
    const Stage stage = static_cast<Stage>(i);
    if (!schedule_.Due(stage, step_)) continue;
    if (hooks_.stage_listener) hooks_.stage_listener->OnStage(stage, step_);
    if (hooks_.clock) {
      const double t0 = hooks_.clock->Seconds();
      RunStage(stage);
      stage_seconds_[static_cast<std::size_t>(i)] += hooks_.clock->Seconds() - t0;
    } else {
      RunStage(stage);
    }
    if (finished_) break;
  }
  ++step_;
  UpdateRunningMetrics();
  if (!finished_) {
    if (!world_.vehicle().X_WB.translation().allFinite()) {
      Finish(false, "numerical_failure", "the vehicle state became non-finite");
    } else if (step_ >= end_step_ && episode_.mode == EpisodeSpec::Mode::kPassive) {
      Finish(true, "passive", "a passive episode (no controller) ran for sim.duration_s");
    } else if (step_ >= end_step_) {
      Finish(false, "timeout", "the run reached sim.duration_s before the task was done");
    }
  }
  world_.DrainEvents(&events_);
  std::stable_sort(events_.begin(), events_.end(),
                   [](const Event& a, const Event& b) { return a.t_s < b.t_s; });
  if (hooks_.observer) {
    for (const Event& e : events_) hooks_.observer->OnEvent(e);
  }
  events_.clear();
  return !finished_;
}

void Simulation::UpdateRunningMetrics() {
  summary_.physics_steps = step_;
  summary_.sim_time_s = time_s();
  summary_.max_contact_impulse_Ns = world_.contact_stats().max_impulse_Ns;
  const bool grasped = world_.gripper().phase == GripperPhase::kGrasped;
  if (grasped && !was_grasped_) {
    valve_angle_at_grasp_rad_ = world_.valve_angle_rad(scenario_.task.valve_index);
  }
  was_grasped_ = grasped;
  const Vec3 p_WB = world_.vehicle().X_WB.translation();
  const double excursion = (p_WB - p_WB_start_).norm();
  if (std::isfinite(excursion)) {
    summary_.vehicle_excursion_m = std::max(*summary_.vehicle_excursion_m, excursion);
  }
  const double clearance_m = FaceClearance_m();
  if (std::isfinite(clearance_m)) {
    summary_.min_face_clearance_m = std::min(*summary_.min_face_clearance_m, clearance_m);
  }
  if (schedule_.Due(Stage::kMetrics, step_ - 1)) {
    nav_error_sq_sum_ += (navigator_.ekf().p_WB_W() - p_WB).squaredNorm();
    ++nav_error_count_;
  }
}

double Simulation::FaceClearance_m() const {
  // The true face of the panel the task is on (all valves share it).
  const Pose3 X_WB = world_.vehicle().X_WB;
  const Pose3 X_BF = X_WB.inverse() * FaceFromValve(world_.X_WV(scenario_.task.valve_index),
                                                    scenario_.panel.stem_length_m);
  return std::min(ArmFaceClearance_m(scenario_.arm, X_BF, world_.joint_angles()),
                  HullFaceClearance_m(hull_B_, X_BF));
}

const RunSummary& Simulation::Run() {
  while (Step()) {
  }
  return summary_;
}

void Simulation::LogRow() {
  if (!hooks_.observer) return;
  FillTrajectoryRow(*this, row_);
  hooks_.observer->OnRow(row_);
}

std::optional<double> Simulation::ValveTurnedSinceGraspDeg() const {
  if (!valve_angle_at_grasp_rad_) return std::nullopt;
  return RadToDeg(world_.valve_angle_rad(scenario_.task.valve_index) - *valve_angle_at_grasp_rad_);
}

void Simulation::FillFinalMetrics() {
  if (nav_error_count_ > 0) {
    summary_.nav_position_rms_m =
        std::sqrt(nav_error_sq_sum_ / static_cast<double>(nav_error_count_));
  }
  if (summary_.camera_frames > 0) {
    summary_.detection_rate =
        static_cast<double>(summary_.detections) / static_cast<double>(summary_.camera_frames);
  }
  summary_.valve_turned_deg = ValveTurnedSinceGraspDeg();
  if (!intervention_) return;
  summary_.ik_fallbacks = intervention_->end_effector_controller().ik_fallbacks();
  if (intervention_->grasp_time_s()) {
    summary_.time_to_grasp_s = *intervention_->grasp_time_s();
    const GraspCheck& check = world_.gripper().last_check;
    summary_.grasp_position_error_m = check.position_error_m;
    summary_.grasp_orientation_error_deg = check.angle_error_deg;
  }
  if (episode_.model && reach_tau_s_.size() >= 2) {
    summary_.rms_to_demo_mean_m = RmsToDemoMean(*episode_.model, reach_tau_s_, reach_p_VE_V_m_);
  }
}

void Simulation::Finish(bool success, std::string outcome, std::string reason) {
  finished_ = true;
  summary_.success = success;
  summary_.outcome = std::move(outcome);
  summary_.reason = std::move(reason);
  FillFinalMetrics();
  Emit({time_s(), "run_end", {{"outcome", summary_.outcome}, {"success", success}}});
}

}  // namespace valvesim
