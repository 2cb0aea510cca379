#pragma once
// Private to sim/world*: Bullet's multibody projected Gauss-Seidel solver, warm-started on its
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

#include <vector>

namespace valvesim {

class WarmStartedSolver final : public btMultiBodyConstraintSolver {
 public:
  /// Solver iterations run in the last step (summed over its islands).
  int iterations_last_step() const { return iterations_last_step_; }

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
};

}  // namespace valvesim
