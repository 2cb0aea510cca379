#pragma once
// Private to sim/world*: the vehicle (floating base) and the ECA 5E arm (4 revolute links) as
// one btMultiBody, with its colliders.
//
// Frames. Bullet's base frame Bt sits at the composite centre C of the hull's rigid and added
// mass (core/hydrodynamics.hpp, VehicleBaseMassProperties), along the principal axes of its
// inertia: X_BBt = (R_BBt, p_BoC_B); R_BBt = I whenever that inertia is diagonal in B. Link i
// of Bullet has its frame K_i at the link's CoM, parallel to the kinematic link frame L_i of
// core/arm_kinematics.hpp: X_LiKi = translation(link_com_m). Hence Bullet's link poses and
// ArmLinkPoses_A agree exactly (tests/sim/arm_test.cpp checks it to 1e-9 m).
// The arm's links do not collide with the vehicle (one multibody, self-collision off).
#include <BulletCollision/CollisionShapes/btCompoundShape.h>

#include <array>
#include <memory>
#include <vector>

#include "core/arm_kinematics.hpp"
#include "core/hydrodynamics.hpp"
#include "core/scenario.hpp"
#include "sim/bullet_world.hpp"

namespace valvesim {

class VehicleMultibody {
 public:
  /// Builds the multibody at the scenario's initial pose and joint angles and adds it to
  /// `bw`, which must outlive this object.
  VehicleMultibody(const Scenario& scenario, BulletWorld* bw);
  ~VehicleMultibody();
  VehicleMultibody(const VehicleMultibody&) = delete;
  VehicleMultibody& operator=(const VehicleMultibody&) = delete;

  btMultiBody* body() { return mb_.get(); }
  const btMultiBody* body() const { return mb_.get(); }

  /// Moves the jaws to the given gap (m): the wrist collider's jaw children.
  void SetJawGap(double gap_m);

  // --- state (true, from Bullet) ---
  Pose3 X_WB() const;
  Vec3 v_WBo_W() const;  // velocity of the B origin, W axes
  Vec3 w_WB_W() const;
  ArmJoints q() const;
  ArmJoints qd() const;
  /// Pose in W of link frame L_i (i in 0..3: slew, upper arm, forearm, wrist), from Bullet.
  Pose3 X_WL(int i) const;
  /// CoM of link i in W.
  Vec3 p_WLcm(int i) const;

  // --- mass facts ---
  const Pose3& X_BBt() const { return X_BBt_; }
  const Vec3& p_BoG_B() const { return p_BoG_B_; }  // the (trimmed) centre of gravity in use
  double total_mass_kg() const;                     // hull + added + links
  /// Centre of the inertial mass (hull rigid + added at C, links at their CoMs), W.
  Vec3 system_com_W() const;
  /// Linear momentum of the same masses, W, kg m/s.
  Vec3 system_momentum_W() const;

  // --- loads for the coming step (Bullet clears them after the step) ---
  /// Force (W axes) at a point given in B.
  void AddForceAtBodyPoint_W(const Vec3& f_W, const Vec3& p_B);
  /// Wrench about the B origin, B axes: (force, moment).
  void AddWrenchAtBodyOrigin_B(const Vec6& wrench_B);
  /// Force (W axes) at the CoM of link i.
  void AddLinkForce_W(int i, const Vec3& f_W);

 private:
  void BuildBase(const Scenario& s);
  void BuildLinks(const ArmParams& arm);
  void BuildColliders(const Scenario& s);
  void BuildWristCollider(const Scenario& s);
  void AddCollider(int part, int link, btCollisionShape* shape, const ContactParams& c);
  btCollisionShape* Keep(std::unique_ptr<btCollisionShape> shape);

  BulletWorld* bw_;
  std::unique_ptr<btMultiBody> mb_;
  Pose3 X_BBt_ = Pose3::Identity();
  Pose3 X_BtB_ = Pose3::Identity();
  Vec3 p_BoG_B_ = Vec3::Zero();
  std::array<Vec3, 4> link_com_L_{};  // CoM of link i in L_i
  std::array<double, 4> link_mass_{};
  Vec3 tool_offset_L3_ = Vec3::Zero();
  GripperParams gripper_;
  std::vector<std::unique_ptr<btCollisionShape>> shapes_;
  btCompoundShape* wrist_shape_ = nullptr;
  std::array<std::unique_ptr<PartCollider>, kNumRobotParts> colliders_;
};

}  // namespace valvesim
