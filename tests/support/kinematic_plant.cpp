#include "support/kinematic_plant.hpp"

#include <algorithm>
#include <cmath>

namespace valvesim {
namespace {

// One explicit step of a rate-limited proportional servo; never passes the target.
double ServoStep(double value, double target, double gain, double max_rate, double h) {
  const double error = target - value;
  const double step = std::clamp(gain * error, -max_rate, max_rate) * h;
  return std::abs(step) >= std::abs(error) ? target : value + step;
}

}  // namespace

KinematicPlant::KinematicPlant(const ArmParams& arm, const KinematicPlantParams& params,
                               const Pose3& X_WB0, const ArmJoints& q0)
    : arm_(arm), params_(params), p_WB_(X_WB0.translation()), yaw_rad_(HeadingOf(X_WB0)), q_(q0) {}

Pose3 KinematicPlant::X_WB() const {
  return MakePose(Eigen::AngleAxisd(yaw_rad_, Vec3::UnitZ()).toRotationMatrix(), p_WB_);
}

void KinematicPlant::Step(double dt_s, const ArmJoints& q_target,
                          const BodyVelocity& nu_command_B) {
  const JointParams* joints[4] = {&arm_.slew, &arm_.elevation, &arm_.elbow, &arm_.roll};
  const int substeps = std::max(1, static_cast<int>(std::ceil(dt_s / params_.max_substep_s)));
  const double h = dt_s / substeps;
  const double a = h / (params_.vehicle_time_constant_s + h);  // stable first-order lag
  for (int k = 0; k < substeps; ++k) {
    for (int i = 0; i < 4; ++i) {
      const JointParams& j = *joints[i];
      q_[i] = ServoStep(q_[i], q_target[i], params_.joint_gain_1_s, j.max_speed_rad_s, h);
      if (!j.continuous) q_[i] = std::clamp(q_[i], j.min_rad, j.max_rad);
    }
    nu_B_ += a * (nu_command_B - nu_B_);
    const Mat3 R_WB = Eigen::AngleAxisd(yaw_rad_, Vec3::UnitZ()).toRotationMatrix();
    p_WB_ += h * (R_WB * nu_B_.head<3>());
    yaw_rad_ = WrapAngle(yaw_rad_ + h * nu_B_[3]);
  }
}

}  // namespace valvesim
