#include "sim/arm_servos.hpp"

#include <algorithm>

#include "core/hydrodynamics.hpp"

namespace valvesim {
namespace {

constexpr double kLimitMaxTorque_Nm = 1000.0;  // a mechanical stop: far above the motors

}  // namespace

ArmServos::ArmServos(const Scenario& s, BulletWorld* bw, btMultiBody* mb)
    : dt_s_(s.sim.physics_dt_s), bw_(bw) {
  const auto joints = s.arm.joints();
  for (std::size_t i = 0; i < 4; ++i) {
    joints_[i] = *joints[i];
    const JointParams& j = joints_[i];
    const int link = static_cast<int>(i);
    motors_[i] = std::make_unique<btMultiBodyJointMotor>(mb, link, 0.0, j.max_torque_Nm * dt_s_);
    motors_[i]->setErp(1.0);
    motors_[i]->setRhsClamp(j.max_speed_rad_s);
    bw_->world.addMultiBodyConstraint(motors_[i].get());
    if (!j.continuous) {
      limits_[i] =
          std::make_unique<btMultiBodyJointLimitConstraint>(mb, link, j.min_rad, j.max_rad);
      limits_[i]->setMaxAppliedImpulse(kLimitMaxTorque_Nm * dt_s_);
      bw_->world.addMultiBodyConstraint(limits_[i].get());
    }
  }
  SetPositionTargets(InitialJoints(s.arm), ArmJoints::Zero());
}

ArmServos::~ArmServos() {
  for (std::size_t i = 0; i < 4; ++i) {
    if (limits_[i]) bw_->world.removeMultiBodyConstraint(limits_[i].get());
    bw_->world.removeMultiBodyConstraint(motors_[i].get());
  }
}

void ArmServos::SetPositionTargets(const ArmJoints& q_rad, const ArmJoints& qd_ff_rad_s) {
  for (std::size_t i = 0; i < 4; ++i) {
    const JointParams& j = joints_[i];
    const int k = static_cast<int>(i);
    const double q = j.continuous ? q_rad[k] : std::clamp(q_rad[k], j.min_rad, j.max_rad);
    // rhs = kp * erp * (q - q_now) / dt + qd_now + kd * (qd_ff - qd_now), erp = 1, kd = 1.
    motors_[i]->setPositionTarget(q, j.position_gain_1_s * dt_s_);
    motors_[i]->setVelocityTarget(std::clamp(qd_ff_rad_s[k], -j.max_speed_rad_s, j.max_speed_rad_s),
                                  1.0);
  }
}

void ArmServos::SetVelocityTargets(const ArmJoints& qd_rad_s) {
  for (std::size_t i = 0; i < 4; ++i) {
    const JointParams& j = joints_[i];
    motors_[i]->setPositionTarget(0.0, 0.0);
    motors_[i]->setVelocityTarget(
        std::clamp(qd_rad_s[static_cast<int>(i)], -j.max_speed_rad_s, j.max_speed_rad_s), 1.0);
  }
}

}  // namespace valvesim
