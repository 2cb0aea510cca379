#include "core/frames.hpp"

#include <algorithm>
#include <cmath>

namespace valvesim {

Pose3 MakePose(const Mat3& R_AB, const Vec3& p_AB_A) {
  Pose3 X_AB = Pose3::Identity();
  X_AB.linear() = R_AB;
  X_AB.translation() = p_AB_A;
  return X_AB;
}

Mat3 RotationFromRpy(double roll_rad, double pitch_rad, double yaw_rad) {
  return (Eigen::AngleAxisd(yaw_rad, Vec3::UnitZ()) * Eigen::AngleAxisd(pitch_rad, Vec3::UnitY()) *
          Eigen::AngleAxisd(roll_rad, Vec3::UnitX()))
      .toRotationMatrix();
}

Mat3 RotationFromRpy(const Vec3& rpy_rad) {
  return RotationFromRpy(rpy_rad.x(), rpy_rad.y(), rpy_rad.z());
}

Vec3 RpyFromRotation(const Mat3& R) {
  // R(2,0) = -sin(pitch); clamp against rounding just outside [-1, 1].
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  double roll = 0.0;
  double yaw = 0.0;
  if (std::abs(R(2, 0)) < 1.0 - 1e-12) {
    roll = std::atan2(R(2, 1), R(2, 2));
    yaw = std::atan2(R(1, 0), R(0, 0));
  } else {
    // Gimbal lock: only roll - yaw (or roll + yaw) is defined; put it all in yaw.
    yaw = std::atan2(-R(0, 1), R(1, 1));
  }
  return {roll, pitch, yaw};
}

double WrapAngle(double angle_rad) {
  // std::remainder(angle, 2 pi), in [-pi, pi]. Up to 9 rad (nearly every angle: learning a
  // DMP wraps some 10^4 of them) without the library call, with the same result: within
  // [-pi, pi] the angle itself (a quotient of at most 1/2 rounds to 0), beyond it the angle
  // minus one turn, which is exact (Sterbenz).
  const double size = std::abs(angle_rad);
  double a = angle_rad;
  if (!(size <= 9.0)) {  // larger, or NaN
    a = std::remainder(angle_rad, 2.0 * kPi);
  } else if (size > kPi) {
    a = angle_rad - std::copysign(2.0 * kPi, angle_rad);
    if (a == 0.0) a = std::copysign(0.0, angle_rad);  // remainder's zero has the angle's sign
  }
  if (a <= -kPi) a += 2.0 * kPi;
  return a;
}

double UnwrapNear(double angle_rad, double reference_rad) {
  return reference_rad + WrapAngle(angle_rad - reference_rad);
}

double RotationAngle(const Mat3& R_AB) {
  const double c = std::clamp((R_AB.trace() - 1.0) / 2.0, -1.0, 1.0);
  return std::acos(c);
}

Mat3 Skew(const Vec3& v) {
  Mat3 S;
  S << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return S;
}

}  // namespace valvesim
