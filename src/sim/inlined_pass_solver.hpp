#pragma once
// Internal: Bullet's sequential-impulse solver with its Gauss–Seidel pass written out.
//
// A physics step of the scene runs up to solver_iterations passes over the solver's rows
// (the sensor spring's six, each contact's normal and two friction rows), and in the wedged
// states most steps run many of them: the passes were 34 % of a fast-task run's
// instructions. Bullet's pass reaches every row through three calls (its loop calls a
// member function through the PLT, which jumps through a function pointer to the row's
// function), and its row functions are compiled without inlining. This pass does the same
// arithmetic on the same rows in the same order, with the row functions inlined:
//
//   1. the joint rows, in Bullet's order, each while the pass is below its own iteration
//      count;
//   2. below the solver's iteration count: every enabled typed constraint's own solve (a
//      no-op for Bullet's current constraints), then the contact rows (impulse ≥ 0), then
//      each friction row with its limits ±μ·(its contact's impulse) while that impulse is
//      positive, then the rolling-friction rows likewise, their limit capped at μ;
//
// and returns the largest squared row velocity change of the pass (Bullet's residual: the
// passes stop once it is at most m_leastSquaresResidualThreshold). Each row's arithmetic
// is that of Bullet 3.24's scalar row functions, operation for operation, so a run is the
// same to the last bit (InlinedPassSolver.* tests a world with joints, contacts, friction,
// rolling friction and the stop; quatasc-run-profile --fingerprints checks whole runs).
// Where this pass would not be Bullet's — a random row order, contacts interleaved with
// their friction, other row functions installed — it leaves the pass to Bullet.

#include <BulletDynamics/ConstraintSolver/btSequentialImpulseConstraintSolver.h>

#include <cstdint>

namespace quatasc::sim::detail {

class InlinedPassSolver : public btSequentialImpulseConstraintSolver {
 public:
  /// Whether solveSingleIteration() is this class's pass for these settings (else Bullet's).
  bool writes_out_the_pass(const btContactSolverInfo& info);

 protected:
  btScalar solveSingleIteration(int iteration, btCollisionObject** bodies, int num_bodies,
                                btPersistentManifold** manifolds, int num_manifolds, btTypedConstraint** constraints,
                                int num_constraints, const btContactSolverInfo& info, btIDebugDraw* debug) override;

 private:
  // Bit i: solver body i cannot move in this step (static, or kinematic: zero inverse mass
  // and inertia). Set at a step's first pass; bodies from the 65th on count as moving.
  void find_fixed_bodies();
  bool moves(int body) const { return body >= 64 || !((fixed_ >> body) & 1); }
  std::uint64_t fixed_ = 0;
};

}  // namespace quatasc::sim::detail
