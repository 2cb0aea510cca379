#include "sim/constraint_solvers.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace valvesim {
namespace {

// Relative to each contact row's effective inverse mass: without it the pivoting failed in 3
// of 4 steps with the hull against the panel, with it in 1 in 800 (1e-9 to 1e-4 alike).
constexpr double kContactCompliance = 1e-6;

double Dot(const btScalar* a, const btScalar* b, int n) {
  double sum = 0.0;
  for (int k = 0; k < n; ++k) sum += a[k] * b[k];
  return sum;
}

}  // namespace

void MultiBodyRowSolver::AddImpulse(btMultiBodySolverConstraint* r, btScalar impulse) {
  r->m_appliedImpulse += impulse;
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

bool MultiBodyRowSolver::Gather() {
  // Rigid bodies and rolling friction have rows this assembly does not cover.
  if (m_tmpSolverContactConstraintPool.size() > 0 ||
      m_tmpSolverNonContactConstraintPool.size() > 0 ||
      m_multiBodyTorsionalFrictionContactConstraints.size() > 0 ||
      m_multiBodySpinningFrictionContactConstraints.size() > 0) {
    return false;
  }
  rows_.clear();
  friction_of_.clear();
  // Dantzig's friction bounds need every friction row after the rows they depend on.
  for (int i = 0; i < m_multiBodyNonContactConstraints.size(); ++i) {
    rows_.push_back(&m_multiBodyNonContactConstraints[i]);
    friction_of_.push_back(-1);
  }
  first_contact_ = rows_.size();
  for (int i = 0; i < m_multiBodyNormalContactConstraints.size(); ++i) {
    rows_.push_back(&m_multiBodyNormalContactConstraints[i]);
    friction_of_.push_back(-1);
  }
  for (int i = 0; i < m_multiBodyFrictionContactConstraints.size(); ++i) {
    rows_.push_back(&m_multiBodyFrictionContactConstraints[i]);
    friction_of_.push_back(static_cast<int>(first_contact_) +
                           m_multiBodyFrictionContactConstraints[i].m_frictionIndex);
  }
  for (const btMultiBodySolverConstraint* r : rows_) {
    if (r->m_multiBodyA == nullptr && r->m_multiBodyB == nullptr) return false;
  }
  return true;
}

double MultiBodyRowSolver::Coupling(const btMultiBodySolverConstraint& i,
                                    const btMultiBodySolverConstraint& j) const {
  // J_i M^-1 J_j^T: row i's Jacobian on each body times row j's unit-impulse velocity change there.
  const auto side = [&](const btMultiBody* mb_i, int jac_i, const btMultiBody* mb_j, int jac_j) {
    if (mb_i == nullptr || mb_i != mb_j) return 0.0;
    return Dot(&m_data.m_jacobians[jac_i], &m_data.m_deltaVelocitiesUnitImpulse[jac_j],
               mb_i->getNumDofs() + 6);
  };
  return side(i.m_multiBodyA, i.m_jacAindex, j.m_multiBodyA, j.m_jacAindex) +
         side(i.m_multiBodyA, i.m_jacAindex, j.m_multiBodyB, j.m_jacBindex) +
         side(i.m_multiBodyB, i.m_jacBindex, j.m_multiBodyA, j.m_jacAindex) +
         side(i.m_multiBodyB, i.m_jacBindex, j.m_multiBodyB, j.m_jacBindex);
}

bool MultiBodyRowSolver::Solve() {
  const int n = static_cast<int>(rows_.size());
  if (n == 0) return true;
  const auto un = static_cast<std::size_t>(n);
  a_.assign(un * un, 0.0);
  b_.resize(un);
  x_.assign(un, 0.0);
  w_.assign(un, 0.0);
  lo_.resize(un);
  hi_.resize(un);
  for (std::size_t i = 0; i < un; ++i) {
    const btMultiBodySolverConstraint& r = *rows_[i];
    for (std::size_t j = i; j < un; ++j) {
      const double c = Coupling(r, *rows_[j]);
      a_[i * un + j] = c;
      a_[j * un + i] = c;
    }
    // A row Bullet disabled (zero effective mass) has no velocity target; with a zero diagonal
    // the step goes to Gauss-Seidel, as a row without effect cannot be pivoted on.
    b_[i] = r.m_jacDiagABInv != 0 ? r.m_rhs / r.m_jacDiagABInv : 0.0;
    if (a_[i * un + i] <= 0) return false;
    // Contacts: a box's face on the panel gives 4 normal rows for 3 degrees of freedom, a
    // singular A; this compliance (relative, physically nothing) keeps the pivots positive.
    if (i >= first_contact_) a_[i * un + i] *= 1.0 + kContactCompliance;
    lo_[i] = r.m_lowerLimit;
    hi_[i] = r.m_upperLimit;
  }
  if (!btSolveDantzigLCP(n, a_.data(), x_.data(), b_.data(), w_.data(), /*nub=*/0, lo_.data(),
                         hi_.data(), friction_of_.data(), scratch_)) {
    return false;
  }
  for (const btScalar v : x_) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

void MultiBodyRowSolver::Apply() {
  for (std::size_t i = 0; i < rows_.size(); ++i)
    AddImpulse(rows_[i], x_[i] - rows_[i]->m_appliedImpulse);
}

btScalar MultiBodyRowSolver::solveGroupCacheFriendlyIterations(
    btCollisionObject** bodies, int num_bodies, btPersistentManifold** manifolds, int num_manifolds,
    btTypedConstraint** constraints, int num_constraints, const btContactSolverInfo& info,
    btIDebugDraw* debug_drawer) {
  if (WantsDirect()) {
    if (Gather() && Solve()) {
      Apply();
      return 0;
    }
    ++fallbacks_;
  }
  return btMultiBodyConstraintSolver::solveGroupCacheFriendlyIterations(
      bodies, num_bodies, manifolds, num_manifolds, constraints, num_constraints, info,
      debug_drawer);
}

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
  // Bullet zeroed the row's applied impulse when it built it.
  if (impulse != 0) AddImpulse(r, impulse);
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
