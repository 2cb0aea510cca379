#pragma once
// Helpers shared by the DMP's sources (core/dmp*.cpp): rotation vectors and the Jacobian of
// the exponential map, the rpy rate map, the window of non-zero weights. Not API.
#include <cmath>

#include "core/dmp.hpp"
#include "core/frames.hpp"

namespace valvesim::dmp_internal {

/// Rotation vector (axis * angle, angle in [0, pi]) of the unit quaternion q: log(q).
inline Vec3 LogRotation(const Eigen::Quaterniond& q_in) {
  Eigen::Quaterniond q = q_in;
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();  // the shorter way round
  const Vec3 v = q.vec();
  const double n = v.norm();
  if (n < 1e-12) return 2.0 * v;  // the limit of 2 atan2(n, w) / n at n -> 0, w -> 1
  return (2.0 * std::atan2(n, q.w()) / n) * v;
}

/// Rotation vector of the rotation matrix R (angle in [0, pi]).
inline Vec3 LogRotation(const Mat3& R) { return LogRotation(Eigen::Quaterniond(R)); }

/// Unit quaternion of the rotation vector r: exp(r).
inline Eigen::Quaterniond ExpRotation(const Vec3& r) {
  const double angle = r.norm();
  if (angle < 1e-12)
    return Eigen::Quaterniond(1.0, 0.5 * r.x(), 0.5 * r.y(), 0.5 * r.z()).normalized();
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, r / angle));
}

/// The rotation vector of the same rotation as r that is closest to `reference`: r moved
/// along its axis by a whole number of turns, (|r| + 2 pi k) r/|r|. This is what keeps a
/// rotation vector continuous along a movement, past an angle of pi.
inline Vec3 UnwrapRotationVector(const Vec3& r, const Vec3& reference) {
  const double n = r.norm();
  if (n < 1e-12) {  // the identity: any axis; take the reference's
    const double m = reference.norm();
    const double k = std::round(m / (2.0 * kPi));
    return k == 0.0 ? r : Vec3(r + (2.0 * kPi * k / m) * reference);
  }
  const Vec3 u = r / n;
  const double k = std::round((u.dot(reference) - n) / (2.0 * kPi));
  return k == 0.0 ? r : Vec3((n + 2.0 * kPi * k) * u);
}

/// Left Jacobian of SO(3) at r: d/dt exp(r) = [J(r) r']x exp(r), so the angular velocity of
/// R = exp(r) R_0 (R_0 constant) is J(r) r', in the frame R is expressed in.
inline Mat3 LeftJacobian(const Vec3& r) {
  const double a = r.norm();
  const Mat3 S = Skew(r);
  if (a < 1e-5) return Mat3::Identity() + 0.5 * S + (1.0 / 6.0) * S * S;
  return Mat3::Identity() + ((1.0 - std::cos(a)) / (a * a)) * S +
         ((a - std::sin(a)) / (a * a * a)) * S * S;
}

/// Inverse of LeftJacobian (singular at |r| = 2 pi k, k >= 1, where it is capped).
inline Mat3 LeftJacobianInverse(const Vec3& r) {
  const double a = r.norm();
  const Mat3 S = Skew(r);
  if (a < 1e-5) return Mat3::Identity() - 0.5 * S + (1.0 / 12.0) * S * S;
  const double tan_half = std::tan(0.5 * a);
  const double cot_half = std::abs(tan_half) > 1e-9 ? 1.0 / tan_half : 1e9;
  return Mat3::Identity() - 0.5 * S + (1.0 / (a * a) - cot_half / (2.0 * a)) * S * S;
}

/// Spatial angular velocity of R = Rz(yaw) Ry(pitch) Rx(roll) from the rpy rates:
/// w = E(rpy) * rpy_rate.
inline Mat3 RpyRateToAngularVelocity(const Vec3& rpy) {
  const double cp = std::cos(rpy.y()), sp = std::sin(rpy.y());
  const double cy = std::cos(rpy.z()), sy = std::sin(rpy.z());
  Mat3 E;
  E << cy * cp, -sy, 0.0, sy * cp, cy, 0.0, -sp, 0.0, 1.0;
  return E;
}

inline Vec3 UnwrapRpyNear(const Vec3& rpy, const Vec3& reference) {
  return {UnwrapNear(rpy.x(), reference.x()), UnwrapNear(rpy.y(), reference.y()),
          UnwrapNear(rpy.z(), reference.z())};
}

/// The Gaussian centre spacing T/(K-1), s.
inline double CenterSpacing(const DmpModel& m) {
  return m.duration_s / static_cast<double>(m.num_basis() - 1);
}

/// How many centres on either side of the nearest one can carry weight: [*lo, *hi) of
/// BasisWeightsWindow spans at most 2 reach + 1 centres.
int BasisWindowReach(const DmpModel& model);

/// The weights of DmpBasisWeights at tau_s, written only for i in [*lo, *hi) (all others are
/// exactly 0). No allocation.
void BasisWeightsWindow(const DmpModel& model, double tau_s, double* h, int* lo, int* hi);

}  // namespace valvesim::dmp_internal
