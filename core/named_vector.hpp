#pragma once
// Four numbers that mean different things - the arm's joint angles, a body velocity, a body
// wrench - each its own type, so one is never passed or assigned where another is meant. Each
// is an Eigen::Vector4d in all else (arithmetic, indexing, head<3>()); an Eigen expression
// becomes one only explicitly (ArmJoints(q + dq)), or by assignment to one.
#include <Eigen/Core>

namespace valvesim {

template <class Tag>
class NamedVector4 : public Eigen::Vector4d {
 public:
  using Base = Eigen::Vector4d;
  NamedVector4() : Base(Base::Zero()) {}
  NamedVector4(double a, double b, double c, double d) : Base(a, b, c, d) {}
  template <class Derived>
  explicit NamedVector4(const Eigen::MatrixBase<Derived>& v) : Base(v) {}
  template <class OtherTag>
  NamedVector4(const NamedVector4<OtherTag>&) = delete;
  NamedVector4(const NamedVector4&) = default;
  NamedVector4& operator=(const NamedVector4&) = default;
  template <class Derived>
  NamedVector4& operator=(const Eigen::MatrixBase<Derived>& v) {
    Base::operator=(v);
    return *this;
  }
  template <class OtherTag>
  NamedVector4& operator=(const NamedVector4<OtherTag>&) = delete;

  static NamedVector4 Zero() { return NamedVector4(); }
};

/// Joint angles (slew, elevation, elbow, roll), rad, or their rates, rad/s.
using ArmJoints = NamedVector4<struct ArmJointsTag>;
/// Body velocity (u, v, w [m/s], r [rad/s]) in B.
using BodyVelocity = NamedVector4<struct BodyVelocityTag>;
/// Body wrench (X, Y, Z [N], N [N m]) in B: surge, sway, heave forces and the yaw moment.
using Wrench4 = NamedVector4<struct Wrench4Tag>;

}  // namespace valvesim
