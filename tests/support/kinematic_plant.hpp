#pragma once
// A kinematic stand-in for the vehicle and arm, for tests and quick studies of the controller
// and the pilot without the physics - NOT a model of the dynamics (sim/ has those).
//   arm:     each joint servo turns at joint_gain_1_s times its angle error, at most its
//            max_speed_rad_s, and stops at its limits (the roll joint is continuous);
//   vehicle: level (roll = pitch = 0), 4 DoF; its body velocity (u, v, w, r) follows the
//            commanded one with a first-order lag, plus pushes that add body velocity at once.
// State changes only in Step(); Step(dt) with dt > 0 integrates exactly that long (explicit
// Euler in sub-steps of at most max_substep_s).
#include "core/arm_kinematics.hpp"
#include "core/arm_model.hpp"
#include "core/frames.hpp"
#include "core/hierarchical_controller.hpp"

namespace valvesim {

struct KinematicPlantParams {
  double joint_gain_1_s = 10.0;          // joint rate per rad of position error
  double vehicle_time_constant_s = 0.4;  // lag of the body velocity behind the command
  double max_substep_s = 0.005;
};

class KinematicPlant {
 public:
  /// X_WB0 must be level (only its heading is kept); q0 within the joint limits.
  KinematicPlant(const ArmParams& arm, const KinematicPlantParams& params, const Pose3& X_WB0,
                 const ArmJoints& q0);

  void Step(double dt_s, const ArmJoints& q_target, const BodyVelocity& nu_command_B);
  /// Adds body velocity (u, v, w, r) at once: a push.
  void Push(const BodyVelocity& delta_nu_B) { nu_B_ += delta_nu_B; }

  Pose3 X_WB() const;
  const ArmJoints& q() const { return q_; }
  const BodyVelocity& nu_B() const { return nu_B_; }
  /// Pose of E in W from the true state.
  Pose3 X_WE() const { return X_WB() * X_BE(arm_, q_); }

 private:
  ArmParams arm_;
  KinematicPlantParams params_;
  Vec3 p_WB_ = Vec3::Zero();
  double yaw_rad_ = 0.0;
  BodyVelocity nu_B_ = BodyVelocity::Zero();
  ArmJoints q_ = ArmJoints::Zero();
};

}  // namespace valvesim
