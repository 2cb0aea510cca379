#pragma once
// Private to sim/world*: the Bullet objects every part of the world shares, and the collider
// that knows which body part it is. Bullet runs in W (NED) with its gravity off: every weight,
// buoyancy and hydrodynamic load is applied explicitly (sim/bullet_conversions.hpp).
#include <BulletCollision/BroadphaseCollision/btDbvtBroadphase.h>
#include <BulletCollision/CollisionDispatch/btCollisionDispatcher.h>
#include <BulletCollision/CollisionDispatch/btDefaultCollisionConfiguration.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

namespace valvesim {

/// Which physical part a collider is (btCollisionObject::getUserIndex()). Moving parts
/// (vehicle and arm) are < kPanelPart; the panel is kPanelPart and valve k is kPanelPart+1+k.
enum BodyPart : int {
  kVehiclePart = 0,
  kArmSlewPart = 1,
  kArmUpperPart = 2,
  kArmForearmPart = 3,
  kArmWristPart = 4,  // wrist with palm and jaws
  kNumRobotParts = 5,
  kPanelPart = 10,
};

/// A multibody link collider that can ignore one other collider (the valve held in the jaws).
/// Bullet's own ignore list is bypassed by btMultiBodyLinkCollider, hence this override.
class PartCollider final : public btMultiBodyLinkCollider {
 public:
  PartCollider(btMultiBody* body, int link, int part) : btMultiBodyLinkCollider(body, link) {
    setUserIndex(part);
    setActivationState(DISABLE_DEACTIVATION);
  }
  void set_ignored(const btCollisionObject* other) { ignored_ = other; }
  bool checkCollideWithOverride(const btCollisionObject* co) const override {
    if (co == ignored_) return false;
    return btMultiBodyLinkCollider::checkCollideWithOverride(co);
  }

 private:
  const btCollisionObject* ignored_ = nullptr;
};

/// The dynamics world and its collaborators, in construction order.
struct BulletWorld {
  btDefaultCollisionConfiguration collision_config;
  btCollisionDispatcher dispatcher{&collision_config};
  btDbvtBroadphase broadphase;
  btMultiBodyConstraintSolver solver;
  btMultiBodyDynamicsWorld world{&dispatcher, &broadphase, &solver, &collision_config};

  BulletWorld(int solver_iterations) {
    world.setGravity(btVector3(0, 0, 0));
    world.getSolverInfo().m_numIterations = solver_iterations;
  }
};

}  // namespace valvesim
