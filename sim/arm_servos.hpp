#pragma once
// Private to sim/world*: the arm's joint servos and mechanical limits.
//
// Each joint has a btMultiBodyJointMotor used as an implicit (constraint-based) servo: every
// step the solver finds the joint torque, within +-max_torque_Nm, that makes the joint rate
// after the step equal to
//     position mode: clamp(qd_ff + position_gain_1_s * (q_target - q), +-max_speed_rad_s)
//     velocity mode: clamp(qd_target, +-max_speed_rad_s)
// Being solved implicitly it is stable at any gain and step (no kd*dt/I limit); the torque
// goes back into the parent link and so into the vehicle. Position targets of limited joints
// are clamped into [min_rad, max_rad]; continuous joints (roll) take the target literally (no
// wrapping). Non-continuous joints also get a btMultiBodyJointLimitConstraint.
#include <BulletDynamics/Featherstone/btMultiBodyJointLimitConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointMotor.h>

#include <array>
#include <memory>

#include "core/arm_kinematics.hpp"
#include "core/scenario.hpp"
#include "sim/bullet_world.hpp"

namespace valvesim {

class ArmServos {
 public:
  /// `mb` is the vehicle multibody whose links 0..3 are the arm; both outlive this object.
  ArmServos(const Scenario& scenario, BulletWorld* bw, btMultiBody* mb);
  ~ArmServos();
  ArmServos(const ArmServos&) = delete;
  ArmServos& operator=(const ArmServos&) = delete;

  void SetPositionTargets(const ArmJoints& q_rad, const ArmJoints& qd_ff_rad_s);
  void SetVelocityTargets(const ArmJoints& qd_rad_s);

 private:
  std::array<JointParams, 4> joints_;
  double dt_s_;
  BulletWorld* bw_;
  std::array<std::unique_ptr<btMultiBodyJointMotor>, 4> motors_;
  std::array<std::unique_ptr<btMultiBodyJointLimitConstraint>, 4> limits_;
};

}  // namespace valvesim
