#include "core/velocity_controller.hpp"

#include <algorithm>
#include <cmath>

namespace valvesim {
namespace {

Vec4 FromVector(const std::vector<double>& v) { return Vec4(v.at(0), v.at(1), v.at(2), v.at(3)); }

// Damping arrays are on (u, v, w, p, q, r); the controlled axes are (u, v, w, r).
Vec4 ControlledAxes(const std::vector<double>& six) {
  return Vec4(six.at(0), six.at(1), six.at(2), six.at(5));
}

}  // namespace

VelocityController::VelocityController(const VelocityControllerParams& params,
                                       const VehicleParams& vehicle)
    : kp_(FromVector(params.kp)),
      ki_(FromVector(params.ki)),
      kd_(FromVector(params.kd)),
      max_(FromVector(params.max_wrench)),
      lin_(params.damping_feedforward ? ControlledAxes(vehicle.linear_damping) : Vec4::Zero()),
      quad_(params.damping_feedforward ? ControlledAxes(vehicle.quadratic_damping) : Vec4::Zero()) {
}

void VelocityController::Reset() {
  integral_.setZero();
  last_nu_.setZero();
  has_last_ = false;
}

Wrench4 VelocityController::Update(const BodyVelocity& nu_ref, const BodyVelocity& nu,
                                   double dt_s) {
  Wrench4 tau;
  for (int i = 0; i < 4; ++i) {
    const double e = nu_ref[i] - nu[i];
    const double ff = (lin_[i] + quad_[i] * std::abs(nu_ref[i])) * nu_ref[i];
    const double d = has_last_ ? -kd_[i] * (nu[i] - last_nu_[i]) / dt_s : 0.0;
    // Candidate integral, its contribution clamped to the output range.
    double integral = integral_[i] + e * dt_s;
    if (ki_[i] > 0.0) integral = std::clamp(integral, -max_[i] / ki_[i], max_[i] / ki_[i]);
    const double raw = ff + kp_[i] * e + ki_[i] * integral + d;
    const bool saturated = std::abs(raw) > max_[i];
    // Conditional integration: do not wind further into a saturated output.
    if (!(saturated && raw * e > 0.0)) integral_[i] = integral;
    const double out = ff + kp_[i] * e + ki_[i] * integral_[i] + d;
    tau[i] = std::clamp(out, -max_[i], max_[i]);
  }
  last_nu_ = nu;
  has_last_ = true;
  return tau;
}

StationKeepingController::StationKeepingController(const StationKeepingParams& params)
    : gain_(FromVector(params.gain_1_s)), max_(FromVector(params.max_velocity)) {}

BodyVelocity StationKeepingController::Update(const Pose3& X_WB, const Vec3& p_WB_des_W,
                                              double yaw_des_rad) const {
  const Mat3 R_WB = X_WB.linear();
  const Vec3 e_B = R_WB.transpose() * (p_WB_des_W - X_WB.translation());
  Vec3 v = gain_.head<3>().cwiseProduct(e_B);
  double scale = 1.0;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(v[i]) > max_[i]) scale = std::min(scale, max_[i] / std::abs(v[i]));
  }
  v *= scale;
  const double yaw = RpyFromRotation(R_WB).z();
  const double r = std::clamp(gain_[3] * WrapAngle(yaw_des_rad - yaw), -max_[3], max_[3]);
  return BodyVelocity(v.x(), v.y(), v.z(), r);
}

}  // namespace valvesim
