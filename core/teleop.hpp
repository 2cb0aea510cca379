#pragma once
// Teleoperation through the hierarchical controller, as the paper's pilot did in ROV mode: a
// joystick sends increments of the end-effector pose, in the axes of the vehicle frame B, and
// the controller moves the arm (and the vehicle when the arm cannot) to the held target.
//
// The held target is kept in the world frame W (from the vehicle pose estimate), so it stays
// put when the vehicle moves - otherwise a target out of the arm's reach would run away with
// the vehicle that is sent to reach it. Increments:
//   dp_B_m      translation of the target, B axes, m
//   dyaw_rad    rotation of the target about z_B, through E, rad
//   dpitch_rad  rotation of the target about y_B, through E, rad
//   droll_rad   rotation about the target's own approach axis z_E (the wrist-roll knob; the
//               paper lists x, y, z, yaw, pitch - with a 4-DoF arm the jaws need the roll too)
// The approach axis of the target is free (it follows the arm: DesiredEePose::align_approach
// false) until the pilot first turns it with dyaw or dpitch; from then on it is held and the
// vehicle aligns the arm's approach with it (at once after each turn: align_now).
#include "core/frames.hpp"
#include "core/hierarchical_controller.hpp"

namespace valvesim {

struct JoystickIncrement {
  Vec3 dp_B_m = Vec3::Zero();
  double dyaw_rad = 0.0;
  double dpitch_rad = 0.0;
  double droll_rad = 0.0;
};

class Teleop {
 public:
  /// Holds the current pose of E in W (X_WB * X_BE from the measured joints).
  explicit Teleop(const Pose3& X_WE_now) { Reset(X_WE_now); }

  void Reset(const Pose3& X_WE_now);

  /// Moves the held target by one increment; X_WB: vehicle pose estimate (gives B's axes).
  void ApplyJoystick(const JoystickIncrement& increment, const Pose3& X_WB);

  /// The held target as the controller's input, in B. While the approach is free, the held
  /// orientation is first turned (minimally) so that its z axis is the achieved approach of
  /// X_WE_now, which keeps the jaw direction meaningful.
  DesiredEePose Request(const Pose3& X_WB, const Pose3& X_WE_now);

  const Pose3& X_WE_target() const { return X_WE_target_; }
  bool approach_locked() const { return approach_locked_; }

 private:
  Pose3 X_WE_target_ = Pose3::Identity();
  bool approach_locked_ = false;
  bool turned_ = false;  // dyaw/dpitch since the last Request
};

}  // namespace valvesim
