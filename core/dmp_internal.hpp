#pragma once
// Helpers shared by core/dmp.cpp (reproduction) and core/dmp_learn.cpp (learning). Not API.
#include <cmath>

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

/// Unit quaternion of the rotation vector r: exp(r).
inline Eigen::Quaterniond ExpRotation(const Vec3& r) {
  const double angle = r.norm();
  if (angle < 1e-12)
    return Eigen::Quaterniond(1.0, 0.5 * r.x(), 0.5 * r.y(), 0.5 * r.z()).normalized();
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, r / angle));
}

}  // namespace valvesim::dmp_internal
