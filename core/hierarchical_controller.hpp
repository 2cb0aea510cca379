#pragma once
// Hierarchical end-effector controller (paper Sec. III-A, Fig. 6): the arm is the precise
// level, the vehicle the coarse one. Each control tick it turns a desired pose of the tool
// centre point E in the body frame B into joint position targets for the arm and a body
// velocity setpoint for the vehicle's velocity controller.
//
// Levels (ControlLevel), chosen every tick with hysteresis:
//   kArm          the analytic IK reaches the target position: the arm goes there; the roll
//                 joint turns the jaws toward the desired orientation; the vehicle keeps
//                 station at the pose latched when this level took over.
//   kVehicleReach the IK fails (out of reach or a joint limit) - an "IK fallback": the arm goes
//                 to the configuration that realises the desired orientation as well as it can
//                 (roll; with align_approach also slew and elevation + elbow for the approach)
//                 nearest the target, else to the closest feasible configuration; the vehicle
//                 moves so that the target comes where such a configuration, goal_margin_rad
//                 inside the limits, puts E. With align_approach the level lasts until the IK
//                 also gives about that approach (within align_enter_deg), so the arm does not
//                 swing to another configuration and back.
//   kVehicleAlign (align_approach only) the IK reaches the position but the approach axis it
//                 gives is off by more than align_enter_deg (at once, with align_now): the arm
//                 tracks the position by IK while the vehicle moves and turns (see below) until
//                 the approach is within align_exit_deg.
//   kBackOff      (with the panel face known, DesiredEePose::X_BF) the arm's configuration for
//                 the target, or the way to it from where the arm is, would bring a joint (slew
//                 link, upper arm, forearm: their ends, less the link radius), the jaws' tips or
//                 the hull (its capsules' end spheres) within keep_out_m of the face, by more than
//                 5 mm (a push, drift, the estimate): the arm holds while the vehicle backs away
//                 along the face's normal, until that configuration clears the face by keep_out_m
//                 plus a hysteresis (2 cm). So the vehicle backs off before the arm swings, and the
//                 approach never pushes the vehicle or the arm into the face. At the other
//                 levels the vehicle moves toward the face no faster than keep_out_gain_1_s
//                 times the clearance's margin over keep_out_m, so it comes up to the keep-out
//                 without crossing it. The cross-bar stands panel.stem_length_m (0.11 m) in
//                 front of the face: at the grasp the jaws' tips clear it by ~0.1 m.
// The arm takes over again only when the IK reaches with ik_enter_margin_rad to spare, and the
// vehicle aims the target goal_margin_rad inside the limits, so levels do not chatter.
//
// Orientation of a 4-DoF arm. The tool position fixes slew, elevation and elbow, hence the
// approach axis z_E; only the roll joint turns E about z_E. So the controller maps a desired
// orientation as follows: the jaws (x_E about z_E) always by the roll joint; the approach axis
// z_E, when align_approach is set, through the vehicle: the arm configuration that realises
// the approach (slew to its heading, elevation + elbow to its pitch; ArmIk::
// ApproachConfiguration) is where the vehicle brings the target (surge, sway, heave), and the
// vehicle turns about the target until that slew is approach_slew_rad (0: the vehicle faces
// along the approach, e.g. squarely the panel). Without align_approach the approach follows from
// the position, as with the paper's position-only IK.
//
// Vehicle body velocity nu_B = (u, v, w, r): surge, sway, heave in m/s along B's axes, yaw rate
// about z_B in rad/s; scaled down as a whole (direction kept) to the limits. Allocation-free
// per tick.
#include <cstdint>
#include <optional>
#include <vector>

#include "core/arm_ik.hpp"
#include "core/arm_kinematics.hpp"
#include "core/controller_model.hpp"
#include "core/end_effector_controller.hpp"
#include "core/frames.hpp"
#include "core/keep_out.hpp"

namespace valvesim {

enum class ControlLevel { kArm, kVehicleReach, kVehicleAlign, kBackOff };

/// "arm", "vehicle_reach", "vehicle_align", "back_off".
const char* ControlLevelName(ControlLevel level);

struct DesiredEePose {
  Pose3 X_BE = Pose3::Identity();  // desired pose of E in B (position and orientation)
  bool align_approach = true;      // use the vehicle to align z_E with X_BE's z axis
  // The requester has just turned the approach on purpose (a pilot's yaw/pitch): align even
  // below align_enter_deg - that deadband is for the drift of the approach with the position.
  bool align_now = false;
  // The panel face as estimated: its frame F in B (origin on the face, z_F into the panel, so
  // a point's clearance is -z of it in F; core/keep_out.hpp). Empty: no face, no keep-out.
  std::optional<Pose3> X_BF = std::nullopt;
};

struct ControllerOutput {
  ArmJoints q_target = ArmJoints::Zero();    // joint position targets, rad
  BodyVelocity nu_B = BodyVelocity::Zero();  // vehicle body-velocity setpoint
  bool station_keeping = true;               // nu_B comes from the hold loop (no motion requested)
  ControlLevel level = ControlLevel::kArm;
  ControlLevel previous_level = ControlLevel::kArm;
  bool switched = false;     // level != previous_level: emit an event
  bool ik_fallback = false;  // this tick entered kVehicleReach: count it (ik_fallbacks)
  IkVerdict ik_verdict = IkVerdict::kReachable;  // of the target position, exact limits
  int ik_limiting_joint = -1;                    // with kJointLimit (0 slew, 1 elevation, 2 elbow)
  double position_error_m = 0.0;                 // |target - E at q_target| (0 when the IK reaches)
  double approach_error_rad = 0.0;  // angle from E's approach at q_target to the desired one
  // With a face: the least clearance to it of the arm (at q_target and on the way) and the hull, m
  // (+inf without a face).
  double face_clearance_m = 0.0;
};

// valvesim's EndEffectorController (core/end_effector_controller.hpp).
class HierarchicalController final : public EndEffectorController {
 public:
  /// Throws std::invalid_argument for a non-planar arm (see ArmIk) or inconsistent params
  /// (align_exit_deg > align_enter_deg, ik_enter_margin_rad > goal_margin_rad). hull_B: the
  /// vehicle's spheres the keep-out checks (HullEndSpheres_B), none by default.
  HierarchicalController(const ArmParams& arm, const ControllerParams& params,
                         std::vector<BodySphere> hull_B = {});

  /// Starts at the arm level, holding the vehicle at X_WB (estimate, W). Called by the
  /// constructor with the identity; call it once the vehicle pose is known.
  void Reset(const Pose3& X_WB) override;

  /// One control tick. target: desired E pose in B; q: measured joints (rad); X_WB: vehicle
  /// pose estimate in W (for station keeping only).
  ControllerOutput Step(const DesiredEePose& target, const ArmJoints& q,
                        const Pose3& X_WB) override;

  ControlLevel level() const { return level_; }
  std::int64_t ik_fallbacks() const override { return ik_fallbacks_; }
  std::int64_t level_switches() const { return level_switches_; }
  const Pose3& X_WB_hold() const { return X_WB_hold_; }
  const ArmIk& ik() const { return ik_; }

 private:
  struct Plan;
  // Where the arm can put E for this target: the approach configuration (align_approach) or
  // the closest feasible one, within the limits shrunk by margin_rad.
  ArmJoints FallbackConfiguration(const DesiredEePose& target, const Plan& plan,
                                  double margin_rad) const;
  void PlanArm(const DesiredEePose& target, const ArmJoints& q, Plan* plan) const;
  void PlanVehicle(const DesiredEePose& target, const Plan& plan, ControllerOutput* out) const;
  // The keep-out (kBackOff in the header comment): may turn the plan into a back-off.
  void KeepOut(const DesiredEePose& target, const ArmJoints& q, Plan* plan) const;
  BodyVelocity HoldVelocity(const Pose3& X_WB) const;
  BodyVelocity Saturate(const BodyVelocity& nu) const;

  ArmParams arm_;
  ControllerParams params_;
  ArmIk ik_;
  Pose3 X_BA_ = Pose3::Identity();
  std::vector<BodySphere> hull_B_;
  ArmJoints q_last_target_ = ArmJoints::Zero();  // the last tick's joint targets
  bool has_last_target_ = false;
  ControlLevel level_ = ControlLevel::kArm;
  Pose3 X_WB_hold_ = Pose3::Identity();
  std::int64_t ik_fallbacks_ = 0;
  std::int64_t level_switches_ = 0;
};

/// Heading (yaw about z_W) of a pose's x axis, rad.
double HeadingOf(const Pose3& X_WB);

}  // namespace valvesim
