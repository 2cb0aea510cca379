#pragma once
// Private to sim/world*: the valve panel as a fixed-base btMultiBody whose base is the panel
// box and whose links are the valves, each hinged about z_P at its stem.
//
// Frames. The base frame sits at the centre of the panel box, X_WPbase = X_WP * (0, 0,
// depth/2), parallel to P. Valve link k's Bullet frame *is* the valve frame V_k of
// core/frames.hpp (origin at the cross-bar centre, x_V along the bar, z_V along the stem into
// the panel); its joint coordinate is the valve angle (rad, from x_P about z_P), so
// X_WV = X_WP * PanelParams::X_PV(k, angle) exactly.
//
// Friction. Breakaway (static) friction is a velocity motor with target 0 whose impulse is
// bounded by breakaway_torque_Nm * dt: below that torque the valve does not move, above it the
// same torque opposes the motion (Coulomb). The viscous part, -viscous * rate, is applied
// explicitly (ValidateScenario keeps viscous * dt / inertia <= 0.5). End stops are joint
// limit constraints. A valve at rest that nothing touches or holds gives its friction row no
// work (its impulse would be exactly zero), so the row is left out of that step's solve.
#include <BulletDynamics/Featherstone/btMultiBodyJointLimitConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointMotor.h>

#include <memory>
#include <vector>

#include "core/scenario.hpp"
#include "sim/bullet_world.hpp"

namespace valvesim {

/// The breakaway friction of one valve: a velocity motor with target 0 that creates its row
/// only when the valve can move this step. Idle: its rate after the step's external torques is
/// exactly zero, no contact manifold with the valve has a point, and no grasp holds it; the row
/// would then have a zero right-hand side and no coupling, so dropping it changes no result.
class ValveFriction final : public btMultiBodyJointMotor {
 public:
  ValveFriction(btMultiBody* body, int link, double max_impulse_Ns,
                const btCollisionObject* valve_collider, btDispatcher* dispatcher)
      : btMultiBodyJointMotor(body, link, 0.0, max_impulse_Ns),
        valve_(valve_collider),
        dispatcher_(dispatcher) {}
  void createConstraintRows(btMultiBodyConstraintArray& rows, btMultiBodyJacobianData& data,
                            const btContactSolverInfo& info) override;
  bool held = false;  // a grasp constraint holds this valve

 private:
  bool Idle() const;
  const btCollisionObject* valve_;
  btDispatcher* dispatcher_;
};

class PanelMultibody {
 public:
  PanelMultibody(const Scenario& scenario, BulletWorld* bw);
  ~PanelMultibody();
  PanelMultibody(const PanelMultibody&) = delete;
  PanelMultibody& operator=(const PanelMultibody&) = delete;

  btMultiBody* body() { return mb_.get(); }
  int num_valves() const { return static_cast<int>(valves_.size()); }

  double angle_rad(int k) const { return mb_->getJointPos(k); }
  double rate_rad_s(int k) const { return mb_->getJointVel(k); }
  /// Pose of valve k's frame V_k in W, from Bullet.
  Pose3 X_WV(int k) const;

  /// Adds an external torque about z_V of valve k for the coming step.
  void AddValveTorque(int k, double torque_Nm) {
    pending_torque_[static_cast<std::size_t>(k)] += torque_Nm;
  }
  /// Applies the viscous friction and the pending torques for the coming step.
  void ApplyLoads();
  /// Whether a grasp constraint holds valve k (its friction row is then always solved).
  void SetHeld(int k, bool held) { friction_[static_cast<std::size_t>(k)]->held = held; }

 private:
  void BuildColliders(const Scenario& s);
  btCollisionShape* Keep(std::unique_ptr<btCollisionShape> shape);

  BulletWorld* bw_;
  std::vector<ValveParams> valves_;
  std::unique_ptr<btMultiBody> mb_;
  std::vector<std::unique_ptr<btCollisionShape>> shapes_;
  std::unique_ptr<PartCollider> panel_collider_;
  std::vector<std::unique_ptr<PartCollider>> valve_colliders_;
  std::vector<std::unique_ptr<ValveFriction>> friction_;
  std::vector<std::unique_ptr<btMultiBodyJointLimitConstraint>> stops_;
  std::vector<double> pending_torque_;
};

}  // namespace valvesim
