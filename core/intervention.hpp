#pragma once
// The autonomous intervention of one episode (paper Sec. II-III; docs/architecture.md, loop stage 4
// and "The intervention"): the task state machine that, each control tick, turns the navigation's
// estimates into arm and vehicle commands through the hierarchical controller.
//
//   wait_for_valve  until navigation has the panel landmark (the valve pose): station keeping,
//                   turned toward the panel's charted place (panel.position_W_m) so that a
//                   panel outside the camera's view is brought into it; lost_valve after
//                   task.wait_for_valve_timeout_s
//   reach           reproduce the learned DMP (desired X_VE in the valve frame, closed loop on
//                   the estimated X_VE), or, when recording, let the pilot teleoperate
//                   until E has played the DMP out and stayed within the trigger distance and
//                   angle of the grasp pose (estimated) for task.grasp_settle_s. While the
//                   valve relative to the vehicle is known worse than task.reach_max_valve_std_m
//                   (the panel long out of sight) the reach pauses: the vehicle holds station,
//                   the arm holds, the DMP's phase stops, until detections bring it back under
//                   half that; lost_valve if that takes task.wait_for_valve_timeout_s
//   grasp           close the gripper on the cross-bar, the arm holding E on it (no approach
//                   re-alignment while the jaws close); the world decides whether it holds,
//                   and the estimate must find the grasp centred (within half the gripper's
//                   tolerances) before the turn
//   retreat         after a failed or off-centre grasp, with task.grasp_retries left: open,
//                   back E off the bar along -z_V, then reach again (the DMP from the start)
//   turn            roll the wrist until the valve, measured through the grasp (IMU orientation
//                   and joint encoders: the jaws' angle about the stem), has turned by
//                   task.turn_deg, while the vehicle keeps station; the wrist goes on past
//                   task.turn_deg by whatever the vehicle's passive roll and the grasp's
//                   compliance take away
//   release         open the gripper; then done
//
// Frames: X_WB is the vehicle pose estimate (EKF position, IMU orientation), X_WV the target
// valve's estimate, X_BE(q) from the joint encoders; so X_VE = X_WV^-1 X_WB X_BE. The
// commanded body velocity nu_B = (u, v, w [m/s], r [rad/s]) goes to the velocity controller.
// Allocation-free per tick except the demonstration record in pilot mode (reserved upfront).
#include <optional>
#include <string>

#include "core/demonstration.hpp"
#include "core/dmp.hpp"
#include "core/end_effector_controller.hpp"
#include "core/hierarchical_controller.hpp"
#include "core/pilot.hpp"
#include "core/scenario.hpp"
#include "core/teleop.hpp"
#include "core/velocity_controller.hpp"

namespace valvesim {

enum class TaskPhase : int {
  kWaitForValve = 0,
  kReach = 1,
  kGrasp = 2,
  kTurn = 3,
  kRelease = 4,
  kDone = 5,
  kFailed = 6,
  kRetreat = 7,
};
/// "wait_for_valve", "reach", "grasp", "turn", "release", "done", "failed", "retreat".
const char* TaskPhaseName(TaskPhase phase);

/// What the gripper reports to the task (a subset of the simulation's gripper phases).
enum class GripperState { kOpen, kMoving, kGrasped, kClosedEmpty };

struct InterventionInputs {
  double t_s = 0.0;
  Pose3 X_WB = Pose3::Identity();     // vehicle pose estimate
  std::optional<Pose3> X_WV;          // target valve estimate (empty before the landmark)
  double valve_relative_std_m = 0.0;  // of the valve relative to the vehicle (ValveEstimate)
  ArmJoints q = ArmJoints::Zero();    // joint encoders, rad
  GripperState gripper = GripperState::kOpen;
  std::string grasp_failure;  // why the last close did not hold (kClosedEmpty)
};

// What the pilot sees on the video, when the panel is in the picture: the gripper against the
// valve as they are (a person judges the two together on one image, not through the navigation
// chain; the pilot adds its own delay and errors). Given to demonstrations only: the autonomous
// reproduction works from the estimate alone. Empty: the pilot works from the estimate too.
struct PilotView {
  std::optional<Pose3> X_VE_seen;
};

enum class GripperCommand { kNone, kClose, kOpen };

struct InterventionCommand {
  ArmJoints q_target = ArmJoints::Zero();
  BodyVelocity nu_B = BodyVelocity::Zero();
  GripperCommand gripper = GripperCommand::kNone;
  TaskPhase phase = TaskPhase::kWaitForValve;
  bool phase_changed = false;
  ControllerOutput controller;  // level, switches and fallbacks of this tick
  bool has_controller = false;  // controller was stepped this tick (reach only)
  bool has_desired = false;     // x_VE_desired is meaningful (reach only)
  Pose3 X_VE_desired = Pose3::Identity();
  Pose3 X_VE = Pose3::Identity();     // estimated, when the valve estimate exists
  double dmp_phase_s = 1.0;           // DMP phase variable s (reproduction), 1 before
  double dmp_tau_s = 0.0;             // DMP phase time
  double valve_turned_rad = 0.0;      // turn: the valve's turn since the grasp, measured through it
  bool reach_paused = false;          // reach: paused on an uncertain valve estimate
  bool reach_paused_changed = false;  // ... this tick paused or resumed
};

class Intervention {
 public:
  enum class Mode { kReproduce, kDemonstrate };

  /// Reproduction of `model` (must outlive nothing: it is copied). Throws std::invalid_argument
  /// for an unusable model. `controller`, when given, takes the hierarchical controller's place
  /// (core/end_effector_controller.hpp) and must outlive the Intervention.
  Intervention(const Scenario& scenario, const DmpModel& model,
               EndEffectorController* controller = nullptr);
  /// Demonstration `demo_index` by the seeded pilot; records X_VE at every reach tick.
  Intervention(const Scenario& scenario, int demo_index,
               EndEffectorController* controller = nullptr);
  // It points into itself (the controller in use may be its own).
  Intervention(const Intervention&) = delete;
  Intervention& operator=(const Intervention&) = delete;

  /// One control tick of length dt_s > 0. pilot_view: what the pilot sees (demonstrations).
  const InterventionCommand& Tick(const InterventionInputs& in, double dt_s,
                                  const PilotView& pilot_view = {});

  Mode mode() const { return mode_; }
  TaskPhase phase() const { return cmd_.phase; }
  bool finished() const { return phase() == TaskPhase::kDone || phase() == TaskPhase::kFailed; }
  /// Failure outcome and reason ("lost_valve", "grasp_failed", "pilot_gave_up", ...), when failed.
  const std::string& failure_outcome() const { return failure_outcome_; }
  const std::string& failure_reason() const { return failure_reason_; }
  /// Time the gripper reported the valve grasped, if it did.
  const std::optional<double>& grasp_time_s() const { return grasp_time_s_; }
  const HierarchicalController& controller() const { return controller_; }
  /// The controller in use: the one given to the constructor, else controller().
  const EndEffectorController& end_effector_controller() const { return *ee_controller_; }
  /// Pilot mode: the demonstration recorded so far (estimated X_VE during the reach).
  const Demonstration& recording() const { return recording_; }
  const std::optional<DmpReproducer>& reproducer() const { return dmp_; }

 private:
  Intervention(const Scenario& scenario, Mode mode, EndEffectorController* controller);
  void Enter(TaskPhase phase, double t_s);
  void Fail(std::string outcome, std::string reason, double t_s);
  void WaitForValve(const InterventionInputs& in);
  // Before the panel is seen: while the arm is within controller.keep_out_m (plus a margin) of
  // the panel's charted face, commands the vehicle away along the face normal; true then.
  bool BackOffFromChartedFace(const InterventionInputs& in);
  void Reach(const InterventionInputs& in, const Pose3& X_WV, double dt_s);
  // Pauses or resumes the reach on the valve estimate's uncertainty; false while paused (the
  // command then holds).
  bool ReachMayGoOn(const InterventionInputs& in);
  void ReachByDmp(const InterventionInputs& in, const Pose3& X_WV, double dt_s);
  void ReachByPilot(const InterventionInputs& in, const Pose3& X_WV);
  void Grasp(const InterventionInputs& in);
  void StartTurn(const InterventionInputs& in);
  void Turn(const InterventionInputs& in, double dt_s);
  void Release(const InterventionInputs& in);
  void Retreat(const InterventionInputs& in);
  // After a failed or off-centre grasp: retreat and reach again if retries and time allow,
  // else fail with outcome and reason.
  void RetryOrFail(const InterventionInputs& in, std::string outcome, std::string reason);
  void Hold(const InterventionInputs& in);
  void StartGrasp(const InterventionInputs& in);
  void StepController(const InterventionInputs& in, DesiredEePose target);

  const Scenario& scenario_;
  Mode mode_;
  TaskParams task_;
  ArmParams arm_;
  HierarchicalController controller_;
  EndEffectorController* ee_controller_;  // the one in use: given, or &controller_
  StationKeepingController station_keeping_;
  std::optional<DmpReproducer> dmp_;
  std::optional<Pilot> pilot_;
  std::optional<Teleop> teleop_;
  Demonstration recording_;
  InterventionCommand cmd_;
  PilotView pilot_view_;  // this tick's
  double phase_start_s_ = 0.0;
  Pose3 X_WB_hold_ = Pose3::Identity();
  ArmJoints q_hold_ = ArmJoints::Zero();
  double roll_command_rad_ = 0.0;
  Mat3 R_WV_turn_ = Mat3::Identity();  // turn: the valve frame estimate latched at the grasp
  double jaw_angle_rad_ = 0.0;         // turn: the jaws' last angle about z of R_WV_turn_
  double turned_rad_ = 0.0;            // turn: the valve's turn so far, measured through the grasp
  std::optional<double> turn_settled_since_s_;  // turn: since when the valve is within
  std::optional<Pose3> X_WV_last_;              // the latest valve estimate seen
  int retries_left_ = 0;
  Vec3 grasp_offset_sum_m_ = Vec3::Zero();  // grasp: estimated p_VE summed over the closing
  double grasp_angle_sum_rad_ = 0.0;        // ... and the jaws' angle error
  int grasp_samples_ = 0;
  std::optional<double> settled_since_s_;  // reach: since when E has been within the trigger
  std::optional<double> played_out_s_;     // reach: when the DMP finished playing out
  bool reach_paused_ = false;              // reach: paused on an uncertain valve estimate ...
  double paused_since_s_ = 0.0;            // ... since then
  bool hold_latched_ = false;              // X_WB_hold_ holds a real pose
  std::optional<double> grasp_time_s_;
  std::string failure_outcome_;
  std::string failure_reason_;
};

/// Pose of E in V from a 6-vector (p_VE_V_m, rpy_VE_rad) and back.
Pose3 PoseFromVec6(const Vec6& x);
Vec6 Vec6FromPose(const Pose3& X_VE, const Vec3& rpy_reference_rad);

}  // namespace valvesim
