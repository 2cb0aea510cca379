#pragma once
// The loop's record of one step (docs/architecture.md, "The loop and its record"): what each
// stage produced from the state at t_n. Every stage reads its inputs from it and writes its
// outputs to it, in the schedule's order; nothing else passes between stages. A stage that is
// not due on a step leaves its fields as they were (the latest navigation estimate, the latest
// command), except the per-step samples (`readings`, `camera`), which hold only this step's.
#include <cstdint>
#include <optional>
#include <string>

#include "core/detection.hpp"
#include "core/frames.hpp"
#include "core/intervention.hpp"
#include "core/navigator.hpp"
#include "core/sensor_model.hpp"

namespace valvesim {

// How a run ended: decided once, by RunMetrics at the metrics stage.
struct RunVerdict {
  bool success = false;
  std::string outcome;  // turned, demonstrated, passive, collision, timeout, ... (RunSummary)
  std::string reason;   // one sentence
};

struct CameraFrame {
  bool occluded = false;                    // no image reached perception (camera_occlusions)
  std::optional<PanelDetection> detection;  // what perception found in the frame
  std::string miss_reason;                  // why it found nothing, when it says
};

struct StepRecord {
  std::int64_t step = 0;  // n
  double t_s = 0.0;       // t_n = n * physics_dt_s, the time of the state every field is of

  // kSensors: the samples due on this step, and the arm's own sensors, read every step: the
  // joint encoders and the gripper's state (with why its last close did not hold, if it did not).
  SensorReadings readings;
  ArmJoints q_encoders = ArmJoints::Zero();
  GripperState gripper = GripperState::kOpen;
  std::string grasp_failure;
  // kCamera: the frame taken on this step, if one was due (and the episode has a camera).
  std::optional<CameraFrame> camera;

  // kNavigation: the estimate after this step's updates.
  Pose3 X_WB_est = Pose3::Identity();             // EKF position with the IMU orientation
  Vec3 v_WB_W_est = Vec3::Zero();                 // EKF velocity, m/s
  double yaw_rate_est_rad_s = 0.0;                // IMU
  Mat3 p_WB_cov = Mat3::Identity();               // EKF position covariance, m^2
  std::optional<LandmarkEstimate> panel;          // the panel landmark
  std::optional<ValveEstimate> valve;             // the target valve from the panel landmark
  std::optional<CameraTickResult> camera_update;  // the filter's verdict on this step's frame
  bool detected = false;  // the latest frame gave a detection the filter took
  // This step's DVL sample ended the filter's trust in model aiding (EkfSlam::model_trusted).
  bool nav_model_fault = false;

  // kTask: the intervention's command of the latest control tick; null before the first one
  // and in a passive episode. Points into the Intervention, which outlives the record.
  const InterventionCommand* command = nullptr;
  bool task_ticked = false;  // the task stage ran on this step

  // kControl: the body wrench the velocity PID asked for on the latest control tick.
  Wrench4 wrench_B;  // (X, Y, Z [N], N [N m])
  // ... and the factor the allocation scaled it by for the saturating thrusters (1: none).
  double allocation_scale = 1.0;

  // kMetrics: set on the step the run ends.
  std::optional<RunVerdict> verdict;
};

}  // namespace valvesim
