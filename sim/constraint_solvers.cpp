#include "sim/constraint_solvers.hpp"

#include <algorithm>

namespace valvesim {

WarmStartedSolver::SolvedRow* WarmStartedSolver::Find(const btMultiBodyConstraint* c, int row) {
  for (SolvedRow& s : solved_) {
    if (s.constraint == c && s.row == row) return &s;
  }
  return nullptr;
}

void WarmStartedSolver::WarmStart(btMultiBodySolverConstraint* r) {
  // The impulse the row ended the last step with is kept by its constraint (Bullet's write-back).
  const SolvedRow* s = Find(r->m_orgConstraint, r->m_orgDofIndex);
  if (s == nullptr || s->step != step_ - 1) return;
  const btScalar impulse = std::clamp(r->m_orgConstraint->getAppliedImpulse(r->m_orgDofIndex),
                                      r->m_lowerLimit, r->m_upperLimit);
  if (impulse == 0) return;
  r->m_appliedImpulse = impulse;
  // As the iterations do: into the solver's velocity increments and the bodies' pending ones.
  if (btMultiBody* a = r->m_multiBodyA) {
    btScalar* dv = &m_data.m_deltaVelocitiesUnitImpulse[r->m_jacAindex];
    a->applyDeltaVeeMultiDof2(dv, impulse);
    applyDeltaVee(dv, impulse, r->m_deltaVelAindex, a->getNumDofs() + 6);
  }
  if (btMultiBody* b = r->m_multiBodyB) {
    btScalar* dv = &m_data.m_deltaVelocitiesUnitImpulse[r->m_jacBindex];
    b->applyDeltaVeeMultiDof2(dv, impulse);
    applyDeltaVee(dv, impulse, r->m_deltaVelBindex, b->getNumDofs() + 6);
  }
}

btScalar WarmStartedSolver::solveGroupCacheFriendlySetup(
    btCollisionObject** bodies, int num_bodies, btPersistentManifold** manifolds, int num_manifolds,
    btTypedConstraint** constraints, int num_constraints, const btContactSolverInfo& info,
    btIDebugDraw* debug_drawer) {
  const btScalar r = btMultiBodyConstraintSolver::solveGroupCacheFriendlySetup(
      bodies, num_bodies, manifolds, num_manifolds, constraints, num_constraints, info,
      debug_drawer);
  for (int i = 0; i < m_multiBodyNonContactConstraints.size(); ++i) {
    btMultiBodySolverConstraint& row = m_multiBodyNonContactConstraints[i];
    if (row.m_orgConstraint != nullptr) WarmStart(&row);
  }
  return r;
}

btScalar WarmStartedSolver::solveSingleIteration(int iteration, btCollisionObject** bodies,
                                                 int num_bodies, btPersistentManifold** manifolds,
                                                 int num_manifolds, btTypedConstraint** constraints,
                                                 int num_constraints,
                                                 const btContactSolverInfo& info,
                                                 btIDebugDraw* debug_drawer) {
  ++iterations_;
  return btMultiBodyConstraintSolver::solveSingleIteration(iteration, bodies, num_bodies, manifolds,
                                                           num_manifolds, constraints,
                                                           num_constraints, info, debug_drawer);
}

btScalar WarmStartedSolver::solveGroupCacheFriendlyFinish(btCollisionObject** bodies,
                                                          int num_bodies,
                                                          const btContactSolverInfo& info) {
  for (int i = 0; i < m_multiBodyNonContactConstraints.size(); ++i) {
    const btMultiBodySolverConstraint& row = m_multiBodyNonContactConstraints[i];
    if (row.m_orgConstraint == nullptr) continue;
    if (SolvedRow* s = Find(row.m_orgConstraint, row.m_orgDofIndex)) {
      s->step = step_;
    } else {
      solved_.push_back({row.m_orgConstraint, row.m_orgDofIndex, step_});
    }
  }
  return btMultiBodyConstraintSolver::solveGroupCacheFriendlyFinish(bodies, num_bodies, info);
}

void WarmStartedSolver::allSolved(const btContactSolverInfo& info, btIDebugDraw* debug_drawer) {
  btMultiBodyConstraintSolver::allSolved(info, debug_drawer);
  // Rows not solved this step are forgotten; a constraint destroyed since cannot be matched.
  std::erase_if(solved_, [this](const SolvedRow& s) { return s.step != step_; });
  ++step_;
  iterations_last_step_ = iterations_;
  iterations_ = 0;
}

}  // namespace valvesim
