#include "core/attitude_filter.hpp"

#include <cmath>
#include <stdexcept>

namespace valvesim {
namespace {

// The rotation of a rotation vector (Exp on SO(3)).
Eigen::Quaterniond QuaternionOf(const Vec3& rotation_vector) {
  const double angle = rotation_vector.norm();
  if (angle < 1e-15) return Eigen::Quaterniond::Identity();
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, rotation_vector / angle));
}

// The rotation vector of a rotation (Log on SO(3)); Eigen's angle of a quaternion is in [0, pi].
Vec3 RotationVectorOf(const Eigen::Quaterniond& q) {
  const Eigen::AngleAxisd aa(q);
  return aa.angle() * aa.axis();
}

}  // namespace

AttitudeFilter::AttitudeFilter(double time_constant_s) : time_constant_s_(time_constant_s) {
  if (!(time_constant_s >= 0.0)) {
    throw std::invalid_argument("AttitudeFilter: the time constant must be >= 0");
  }
}

ImuSample AttitudeFilter::Update(const ImuSample& measured) {
  if (time_constant_s_ <= 0.0) return measured;
  const Eigen::Quaterniond q_meas(measured.R_WB);
  const double dt = measured.t_s - t_s_;
  if (!started_) {
    q_WB_ = q_meas.normalized();
  } else if (dt > 0.0) {
    const Vec3 w_B = 0.5 * (w_WB_B_ + measured.w_WB_B);
    const Eigen::Quaterniond q_pred = (q_WB_ * QuaternionOf(w_B * dt)).normalized();
    const double k = -std::expm1(-dt / time_constant_s_);
    const Vec3 e_W = RotationVectorOf(q_meas * q_pred.conjugate());
    q_WB_ = (QuaternionOf(k * e_W) * q_pred).normalized();
  }
  started_ = true;
  t_s_ = measured.t_s;
  w_WB_B_ = measured.w_WB_B;
  ImuSample filtered = measured;
  filtered.R_WB = q_WB_.toRotationMatrix();
  return filtered;
}

double AttitudeFilter::SteadyStateStd_rad(double dt_s, double orientation_std_rad,
                                          double rate_std_rad_s) const {
  if (time_constant_s_ <= 0.0 || !(dt_s > 0.0)) return orientation_std_rad;
  const double k = -std::expm1(-dt_s / time_constant_s_);
  const double so2 = orientation_std_rad * orientation_std_rad;
  const double sg2 = rate_std_rad_s * rate_std_rad_s * dt_s * dt_s;
  return std::sqrt((k * k * so2 + (1.0 - k) * (1.0 - k) * sg2) / (1.0 - (1.0 - k) * (1.0 - k)));
}

}  // namespace valvesim
