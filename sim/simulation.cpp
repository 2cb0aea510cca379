#include "sim/simulation.hpp"

#include <algorithm>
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
      velocity_controller_(scenario.vehicle_control.velocity, scenario.vehicle),
      metrics_(scenario, episode, world_) {
  if (hooks_.perception) {
    perception_ = hooks_.perception;
  } else if (scenario.camera.mode == "model") {
    own_perception_ = std::make_unique<ModelPerception>(scenario);
    perception_ = own_perception_.get();
  } else if (scenario.camera.mode == "render" && episode.mode != EpisodeSpec::Mode::kPassive) {
    throw std::invalid_argument("camera.mode \"render\" needs the vision pipeline as perception");
  }
  control_dt_s_ = 1.0 / scenario.sim.control_rate_hz;
  // Navigation starts from a noisy fix; step 0's sensor stage gives it the first samples.
  const InitialFix fix = sensors_.MakeInitialFix(0, world_.vehicle());
  navigator_.Start(fix.t_s, fix.p_WB_W, fix.v_WB_W);
  ReadEstimate();
  events_.reserve(64);
  columns_ = TrajectoryColumns(*this);
  row_.resize(columns_.size());
  if (hooks_.observer) hooks_.observer->OnColumns(columns_);
}

bool Simulation::Step() {
  if (finished_) return false;
  record_.step = step_;
  record_.t_s = time_s();
  record_.camera.reset();
  record_.camera_update.reset();
  record_.task_ticked = false;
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
    if (finished_) break;  // the metrics stage ended the run: the state stays at t_n
  }
  if (!finished_) ++step_;
  world_.DrainEvents(&events_);
  std::stable_sort(events_.begin(), events_.end(),
                   [](const Event& a, const Event& b) { return a.t_s < b.t_s; });
  if (hooks_.observer) {
    for (const Event& e : events_) hooks_.observer->OnEvent(e);
  }
  events_.clear();
  return !finished_;
}

const RunSummary& Simulation::Run() {
  while (Step()) {
  }
  return summary();
}

void Simulation::RunStage(Stage stage) {
  switch (stage) {
    case Stage::kSensors:
      SensorStage();
      break;
    case Stage::kCamera:
      CameraStage();
      break;
    case Stage::kNavigation:
      NavigationStage();
      break;
    case Stage::kTask:
      TaskStage();
      break;
    case Stage::kControl:
      ControlStage();
      break;
    case Stage::kMetrics:
      MetricsStage();
      break;
    case Stage::kPerturbations:
      world_.ApplyPerturbations();
      break;
    case Stage::kHydrodynamics:
      world_.ApplyHydrodynamics();
      break;
    case Stage::kPhysics:
      world_.StepPhysics();
      break;
  }
}

// 1. sensors: the IMU, DVL and depth samples due at t_n, of the true state; the encoders and
// the gripper.
void Simulation::SensorStage() {
  sensors_.Sample(step_, world_.vehicle(), &record_.readings);
  record_.q_encoders = world_.joint_angles();
  const GripperStatus& gripper = world_.gripper();
  record_.gripper = ToGripperState(gripper.phase);
  if (gripper.has_check && !gripper.last_check.ok) {
    record_.grasp_failure = gripper.last_check.message;  // reuses its capacity once grown
  } else {
    record_.grasp_failure.clear();
  }
}

// 2. camera: a frame of the scene, with navigation's latest prediction of the panel as the
// tracking prior.
void Simulation::CameraStage() {
  if (!perception_) return;
  CameraFrame& frame = record_.camera.emplace();
  frame.occluded = world_.camera_occluded();
  if (frame.occluded) {  // no image reaches perception (scenario.camera_occlusions)
    frame.miss_reason = "the camera's view was occluded (camera_occlusions)";
    return;
  }
  std::optional<Pose3> prior_X_CP;
  if (record_.panel) {
    const Pose3 X_WC = record_.X_WB_est * scenario_.camera.X_BC();
    prior_X_CP = X_WC.inverse() * record_.panel->X_WP();
  }
  if (perception_->Observe(world_.scene_state(), prior_X_CP, &detection_)) {
    frame.detection = detection_;
  } else {
    frame.miss_reason = perception_->MissReason();
  }
}

// 3. navigation: the EKF's updates on the samples and the frame -> the estimate.
void Simulation::NavigationStage() {
  // Model-aided prediction: the force commanded at the last control tick, as far as the
  // saturating thrusters let the allocation give it, acted over the step just simulated,
  // [t_n-1, t_n], which the predictions to t_n cover. While the jaws hold a valve the vehicle
  // is tied to the panel, which the free vehicle's model does not know.
  navigator_.OnCommand(scenario_.sim.physics_dt_s,
                       record_.allocation_scale * record_.wrench_B.head<3>(),
                       record_.gripper == GripperState::kGrasped);
  record_.nav_model_fault = navigator_.OnSensors(record_.readings).model_fault;
  if (record_.nav_model_fault) {
    const EkfSlam::ModelCheck& c = *navigator_.ekf().model_fault();
    Emit({record_.t_s,
          "navigation_model_fault",
          {{"window", static_cast<std::int64_t>(c.window)},
           {"sum_mahalanobis_sq", c.sum_d2},
           {"gate", c.gate},
           {"message",
            std::string("the DVL innovations are inconsistent with model-aided prediction (a "
                        "thruster not doing what it is told?): constant-velocity prediction from "
                        "now on")}}});
  }
  const bool sampled =
      record_.readings.imu || record_.readings.dvl || record_.readings.depth || record_.camera;
  if (record_.camera) {
    const CameraFrame& frame = *record_.camera;
    const PanelDetection* d = frame.detection ? &*frame.detection : nullptr;
    const CameraTickResult r = navigator_.OnCamera(record_.t_s, d);
    record_.camera_update = r;
    record_.detected =
        r.update == UpdateResult::kAccepted || r.update == UpdateResult::kInitialized ||
        r.update == UpdateResult::kReacquired || r.update == UpdateResult::kReinitialized;
    EmitDetectionEvents(frame, r);
  }
  // The filter moves only on samples and frames: between them the estimate stands.
  if (sampled) ReadEstimate();
}

void Simulation::ReadEstimate() {
  const Mat3 R_WB = navigator_.imu() ? navigator_.imu()->R_WB : Mat3::Identity();
  record_.X_WB_est = MakePose(R_WB, navigator_.ekf().p_WB_W());
  record_.v_WB_W_est = navigator_.ekf().v_WB_W();
  record_.yaw_rate_est_rad_s = navigator_.imu() ? navigator_.imu()->w_WB_B.z() : 0.0;
  record_.p_WB_cov = navigator_.ekf().cov_p_WB();
  record_.panel = navigator_.ekf().landmark(0);
  record_.valve = navigator_.valve(scenario_.task.valve_index);
}

void Simulation::EmitDetectionEvents(const CameraFrame& frame, const CameraTickResult& r) {
  const double t_s = record_.t_s;
  if (frame.detection && r.update == UpdateResult::kRejected) {
    Emit({t_s, "detection_rejected", {{"mahalanobis_sq", navigator_.ekf().last_mahalanobis_sq()}}});
  }
  if (r.update == UpdateResult::kReinitialized) Emit({t_s, "landmark_reinitialized", {}});
  if (r.transition == DetectionTransition::kNone) return;
  Event event{t_s, DetectionTransitionName(r.transition), {}};
  if (r.transition == DetectionTransition::kLost) {  // why the last frame gave nothing
    const std::string why =
        frame.detection ? "the navigation filter rejected the detection" : frame.miss_reason;
    if (!why.empty()) event.data.emplace_back("reason", why);
  }
  Emit(std::move(event));
}

// 4. task: the intervention's state machine on the estimate -> this tick's command.
void Simulation::TaskStage() {
  if (!intervention_) return;
  InterventionInputs in;
  in.t_s = record_.t_s;
  in.X_WB = record_.X_WB_est;
  if (record_.valve) {
    in.X_WV = record_.valve->X_WV;
    in.valve_relative_std_m = record_.valve->relative_position_std_m;
  }
  in.q = record_.q_encoders;
  in.gripper = record_.gripper;
  in.grasp_failure = record_.grasp_failure;
  PilotView pilot_view;  // a demonstration's pilot sees the panel on the video when it is seen
  if (episode_.mode == EpisodeSpec::Mode::kDemonstrate && record_.detected) {
    pilot_view.X_VE_seen = world_.X_WV(scenario_.task.valve_index).inverse() * world_.X_WE();
  }
  const InterventionCommand& cmd = intervention_->Tick(in, control_dt_s_, pilot_view);
  record_.command = &cmd;
  record_.task_ticked = true;
  EmitCommandEvents(cmd, in.valve_relative_std_m);
}

void Simulation::EmitCommandEvents(const InterventionCommand& cmd, double valve_std_m) {
  const double t_s = record_.t_s;
  if (cmd.phase_changed) {
    Emit({t_s, "task_phase", {{"phase", std::string(TaskPhaseName(cmd.phase))}}});
  }
  if (cmd.reach_paused_changed) {
    Emit(
        {t_s, cmd.reach_paused ? "reach_paused" : "reach_resumed", {{"valve_std_m", valve_std_m}}});
  }
  if (cmd.has_controller && cmd.controller.switched) {
    Event e{t_s,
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
}

// 5. control: the command to the actuators - joint servo targets, the gripper, and the body
// velocity through the PID (on the estimated velocity, rotated into B, and the IMU yaw rate) to
// the thruster allocation.
void Simulation::ControlStage() {
  const InterventionCommand* cmd = record_.command;
  if (!cmd || !record_.task_ticked) return;
  world_.SetJointTargets(cmd->q_target);
  if (cmd->gripper == GripperCommand::kClose) world_.CloseGripper();
  if (cmd->gripper == GripperCommand::kOpen) world_.OpenGripper();
  BodyVelocity nu_meas;
  nu_meas << record_.X_WB_est.linear().transpose() * record_.v_WB_W_est, record_.yaw_rate_est_rad_s;
  record_.wrench_B = velocity_controller_.Update(cmd->nu_B, nu_meas, control_dt_s_);
  record_.allocation_scale = world_.RequestBodyWrench(record_.wrench_B).scale;
}

// 6. metrics: RunMetrics on the record and the true state; the row; the end of the run.
void Simulation::MetricsStage() {
  const bool row_due = schedule_.RowDue(step_);
  record_.verdict = metrics_.Update(record_, world_, intervention_.get(), row_due);
  if (row_due || record_.verdict) LogRow();  // the final state always has its row
  if (!record_.verdict) return;
  finished_ = true;
  Emit({record_.t_s,
        "run_end",
        {{"outcome", record_.verdict->outcome}, {"success", record_.verdict->success}}});
}

void Simulation::LogRow() {
  if (!hooks_.observer) return;
  FillTrajectoryRow(*this, row_);
  hooks_.observer->OnRow(row_);
}

void Simulation::Emit(Event event) { events_.push_back(std::move(event)); }

}  // namespace valvesim
