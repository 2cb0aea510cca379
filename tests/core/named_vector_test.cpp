// Joint angles, body velocities and wrenches are distinct types: none passes for another.
#include "core/named_vector.hpp"

#include <gtest/gtest.h>

#include <type_traits>

namespace valvesim {
namespace {

static_assert(!std::is_convertible_v<ArmJoints, BodyVelocity>);
static_assert(!std::is_convertible_v<BodyVelocity, Wrench4>);
static_assert(!std::is_constructible_v<Wrench4, BodyVelocity>);
static_assert(!std::is_assignable_v<BodyVelocity&, ArmJoints>);
static_assert(!std::is_assignable_v<ArmJoints&, Wrench4>);
// A plain vector or an expression becomes one only when said so.
static_assert(!std::is_convertible_v<Eigen::Vector4d, ArmJoints>);
static_assert(std::is_constructible_v<ArmJoints, Eigen::Vector4d>);
static_assert(std::is_assignable_v<ArmJoints&, Eigen::Vector4d>);
// ... and each is a Vector4d for Eigen.
static_assert(std::is_convertible_v<const ArmJoints&, const Eigen::Vector4d&>);

TEST(NamedVector, IsAVector4dThatStartsAtZero) {
  const ArmJoints q;
  EXPECT_EQ(q, Eigen::Vector4d::Zero());
  ArmJoints a(0.1, 0.2, 0.3, 0.4);
  a = a + ArmJoints(1.0, 1.0, 1.0, 1.0);  // arithmetic gives an Eigen expression, assigned back
  EXPECT_DOUBLE_EQ(a[2], 1.3);
  EXPECT_EQ(BodyVelocity(a.cwiseAbs())[0], 1.1);
}

}  // namespace
}  // namespace valvesim
