#pragma once
// The one place where Eigen and Bullet types meet. Bullet runs in the world frame W (NED)
// directly: gravity is off in Bullet and every weight, buoyancy and hydrodynamic force is
// applied explicitly, so Bullet's "up" never matters. Bullet is built in double precision
// (BT_USE_DOUBLE_PRECISION, the *-float64 libraries): btScalar is double.
#include <LinearMath/btQuaternion.h>
#include <LinearMath/btTransform.h>
#include <LinearMath/btVector3.h>

#include "core/frames.hpp"

static_assert(sizeof(btScalar) == sizeof(double), "valvesim needs Bullet's double-precision build");

namespace valvesim {

inline btVector3 ToBt(const Vec3& v) { return btVector3(v.x(), v.y(), v.z()); }
inline Vec3 FromBt(const btVector3& v) { return Vec3(v.x(), v.y(), v.z()); }

inline btMatrix3x3 ToBt(const Mat3& R) {
  return btMatrix3x3(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1),
                     R(2, 2));
}
inline Mat3 FromBt(const btMatrix3x3& m) {
  Mat3 R;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) R(i, j) = m[i][j];
  return R;
}

/// Bullet quaternions are (x, y, z, w); Eigen's constructor takes (w, x, y, z).
inline btQuaternion ToBt(const Eigen::Quaterniond& q) {
  return btQuaternion(q.x(), q.y(), q.z(), q.w());
}
inline Eigen::Quaterniond FromBt(const btQuaternion& q) {
  return Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z());
}

inline btTransform ToBt(const Pose3& X) {
  return btTransform(ToBt(Mat3(X.linear())), ToBt(Vec3(X.translation())));
}
inline Pose3 FromBt(const btTransform& t) {
  return MakePose(FromBt(t.getBasis()), FromBt(t.getOrigin()));
}

}  // namespace valvesim
