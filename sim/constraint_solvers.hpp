#pragma once
// Private to sim/world*: the two constraint solvers sim.solver chooses between, over the rows
// Bullet builds each step for the multibody constraints and the contacts.
//
// DirectSolver ("direct") solves the step's rows as one boxed LCP, A x = b + w with lo <= x <= hi
// and friction bounded by its contact's normal impulse, by Dantzig's pivoting (Bullet's
// btSolveDantzigLCP): exact whatever the mass ratios, so the grasped closed chain (below) is
// solved in one go. A is assembled here from the multibody rows (J_i M^-1 J_j^T from Bullet's
// Jacobians and unit-impulse velocity changes); Bullet's own btMultiBodyMLCPConstraintSolver is
// not used because its assembly reads the rigid-body pool at index -1 for rows against the fixed
// world (every servo row), which made its pivoting fail at random. A step whose pivoting fails,
// or that has rows this assembly does not cover (rigid bodies, rolling friction), is solved by
// Gauss-Seidel instead and counted.
//
// WarmStartedSolver ("gauss_seidel") is Bullet's projected Gauss-Seidel, warm-started on its
// joint rows.
//
// Bullet builds the rows of the multibody constraints (the arm's servos, the valves' friction and
// end stops, the grasp's fixed constraint) afresh each step and starts its iterations from zero
// impulse, so an arm that holds a pose spends sim.solver_iterations re-finding the impulses of the
// step before. Here each such row starts from the impulse it ended the previous step with (when
// it was solved in that step; clamped to its present bounds): a steady arm converges in one
// iteration and stops at the residual threshold. Contacts are not warm-started (as in Bullet's
// default). Bullet's own articulated warm start (SOLVER_USE_ARTICULATED_WARMSTARTING) is not
// used: it warm-starts contacts too, and rows that were not solved in the last step.
//
// What it does not fix: while the valve is grasped the rows form a closed chain (vehicle - arm -
// grasp - valve - panel) from the vehicle's hundreds of kilograms to a 0.5 kg valve link, and
// Gauss-Seidel contracts its error by only 1-2% per iteration; warm-started or not, all
// iterations run there (docs/architecture.md, Costs).
//
// Deterministic: rows are matched by (constraint, row) in the solver's order; no clock, no
// unordered container. No allocation per step once the set of rows has been seen.
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/MLCPSolvers/btDantzigLCP.h>

#include <vector>

namespace valvesim {

/// What the solvers share: putting an impulse on a row outside Bullet's iterations, and the
/// direct solve of a step's rows.
class MultiBodyRowSolver : public btMultiBodyConstraintSolver {
 public:
  /// Steps solved by Gauss-Seidel because the direct solve was wanted but failed or did not apply.
  int fallbacks() const { return fallbacks_; }

 protected:
  /// Adds `impulse` to row r's applied impulse as Bullet's iterations do: into the solver's
  /// velocity increments and the bodies' pending ones (Bullet 3.24 updates the bodies during the
  /// iterations, DIRECTLY_UPDATE_VELOCITY_DURING_SOLVER_ITERATIONS).
  void AddImpulse(btMultiBodySolverConstraint* r, btScalar impulse);
  /// Whether this step's rows are to be solved directly: then as one LCP, the impulses applied on
  /// top of any already applied; where the assembly does not cover the rows or the pivoting
  /// fails, by Bullet's iterations, the fallback counted.
  virtual bool WantsDirect() const = 0;
  btScalar solveGroupCacheFriendlyIterations(btCollisionObject** bodies, int num_bodies,
                                             btPersistentManifold** manifolds, int num_manifolds,
                                             btTypedConstraint** constraints, int num_constraints,
                                             const btContactSolverInfo& info,
                                             btIDebugDraw* debug_drawer) override;

 private:
  bool Gather();
  double Coupling(const btMultiBodySolverConstraint& i, const btMultiBodySolverConstraint& j) const;
  bool Solve();
  void Apply();

  std::vector<btMultiBodySolverConstraint*> rows_;
  std::vector<btScalar> a_, b_, x_, w_, lo_, hi_;
  std::size_t first_contact_ = 0;
  std::vector<int> friction_of_;  // index in rows_ of a friction row's normal row, else -1
  btDantzigScratchMemory scratch_;
  int fallbacks_ = 0;
};

class DirectSolver final : public MultiBodyRowSolver {
 protected:
  bool WantsDirect() const override { return true; }
};

// With set_direct(true) ("hybrid", while the jaws hold a valve) the warm-started solver solves
// the step's rows directly instead of iterating, Gauss-Seidel being where the direct solve does
// not apply; the rows' impulses are kept for the warm start all the same.
class WarmStartedSolver final : public MultiBodyRowSolver {
 public:
  /// Solver iterations run in the last step (summed over its islands).
  int iterations_last_step() const { return iterations_last_step_; }
  void set_direct(bool direct) { direct_ = direct; }

  void allSolved(const btContactSolverInfo& info, btIDebugDraw* debug_drawer) override;

 protected:
  btScalar solveGroupCacheFriendlySetup(btCollisionObject** bodies, int num_bodies,
                                        btPersistentManifold** manifolds, int num_manifolds,
                                        btTypedConstraint** constraints, int num_constraints,
                                        const btContactSolverInfo& info,
                                        btIDebugDraw* debug_drawer) override;
  btScalar solveSingleIteration(int iteration, btCollisionObject** bodies, int num_bodies,
                                btPersistentManifold** manifolds, int num_manifolds,
                                btTypedConstraint** constraints, int num_constraints,
                                const btContactSolverInfo& info,
                                btIDebugDraw* debug_drawer) override;
  btScalar solveGroupCacheFriendlyFinish(btCollisionObject** bodies, int num_bodies,
                                         const btContactSolverInfo& info) override;
  bool WantsDirect() const override { return direct_; }

 private:
  struct SolvedRow {
    const btMultiBodyConstraint* constraint;
    int row;
    long step;  // the step it was last solved in
  };
  SolvedRow* Find(const btMultiBodyConstraint* c, int row);
  void WarmStart(btMultiBodySolverConstraint* r);

  std::vector<SolvedRow> solved_;
  long step_ = 0;
  int iterations_ = 0;
  int iterations_last_step_ = 0;
  bool direct_ = false;
};

}  // namespace valvesim
