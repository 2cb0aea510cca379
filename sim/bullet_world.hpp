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

#include <memory>
#include <string>

#include "core/scenario.hpp"
#include "sim/constraint_solvers.hpp"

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

/// A multibody link collider tagged with its part. The wrist (palm and jaws) does not collide
/// with the valve handles: the jaws close kinematically, with unbounded force, and would drag a
/// misaligned cross-bar into line; the grasp test (sim/grasp.hpp) decides instead whether the
/// bar is held. Everything else collides (self-collision within a multibody is off).
class PartCollider final : public btMultiBodyLinkCollider {
 public:
  PartCollider(btMultiBody* body, int link, int part) : btMultiBodyLinkCollider(body, link) {
    setUserIndex(part);
    setActivationState(DISABLE_DEACTIVATION);
  }
  bool checkCollideWithOverride(const btCollisionObject* co) const override {
    if (IsWristAndValve(getUserIndex(), co->getUserIndex())) return false;
    return btMultiBodyLinkCollider::checkCollideWithOverride(co);
  }

 private:
  static bool IsWristAndValve(int a, int b) {
    return (a == kArmWristPart && b > kPanelPart) || (b == kArmWristPart && a > kPanelPart);
  }
};

/// The constraint solver stops iterating early once the largest squared velocity correction of
/// an iteration falls below this ((m/s)^2 and (rad/s)^2: about 1e-6 m/s). Deterministic.
inline constexpr double kSolverResidualThreshold = 1e-12;

/// The dynamics world and its collaborators, in construction order. The solver is the one
/// sim.solver names (sim/constraint_solvers.hpp); exactly one of `direct` and `gauss_seidel` is
/// set, and points at it.
struct BulletWorld {
  btDefaultCollisionConfiguration collision_config;
  btCollisionDispatcher dispatcher{&collision_config};
  btDbvtBroadphase broadphase;
  DirectSolver* direct = nullptr;
  WarmStartedSolver* gauss_seidel = nullptr;  // "gauss_seidel" and "hybrid"
  bool hybrid = false;
  std::unique_ptr<btMultiBodyConstraintSolver> solver;
  btMultiBodyDynamicsWorld world;

  explicit BulletWorld(const SimParams& sim)
      : hybrid(sim.solver == "hybrid"),
        solver(MakeSolver(sim.solver)),
        world(&dispatcher, &broadphase, solver.get(), &collision_config) {
    world.setGravity(btVector3(0, 0, 0));
    world.getSolverInfo().m_numIterations = sim.solver_iterations;
    world.getSolverInfo().m_leastSquaresResidualThreshold = kSolverResidualThreshold;
  }

  /// The gripper holds a valve (true) or lets go: with "hybrid", the rows of the closed chain
  /// vehicle - arm - valve - panel are solved directly while it holds.
  void SetClosedChain(bool closed) {
    if (hybrid) gauss_seidel->set_direct(closed);
  }

 private:
  std::unique_ptr<btMultiBodyConstraintSolver> MakeSolver(const std::string& kind) {
    if (kind == "direct") {
      auto s = std::make_unique<DirectSolver>();
      direct = s.get();
      return s;
    }
    auto s = std::make_unique<WarmStartedSolver>();
    gauss_seidel = s.get();
    return s;
  }
};

}  // namespace valvesim
