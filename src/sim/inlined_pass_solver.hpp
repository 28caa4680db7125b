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
//
// Extrapolation (off unless set_extrapolation_every() is given a count: the scene key
// simulation.solver_extrapolation_every_passes, 0 in the shipped scenes). In the wedged states
// the passes converge linearly and slowly — the tool is held by the stiff spring against two or
// three contacts, and each pass removes a few per cent of the error — so that a fifth of a
// fast-task run's physics steps ran 20 to 50 passes. Every `every` passes, where the step has
// not stopped, the rows' impulses are extrapolated along the passes' own path (Aitken's Δ²:
// with d_k the change of the impulse vector in pass k and ρ = d_k·d_{k−1} / d_{k−1}·d_{k−1} the
// rate at which the changes shrink, λ += d_k·ρ/(1 − ρ), the sum of the changes still to come,
// at most kMaxExtrapolation·d_k), kept within each row's limits (a friction row's from its
// normal's new impulse), and the bodies' velocity changes moved with them. At least `every`
// passes follow it to correct what it overshot, and the step stops as before, once no row's
// velocity changes by more than the scene's tolerance. It follows the passes towards the fixed
// point they were approaching rather than solving for one: a direct solve of the rows found
// other fixed points in wedged steps (large opposed normal impulses). It is not shipped: it
// saves 9 % of a fast-task run and is the plain passes' physics only to within the passes'
// own tolerance (docs/performance.md#extrapolated-passes has both, and the held-out runs).

#include <BulletDynamics/ConstraintSolver/btSequentialImpulseConstraintSolver.h>

#include <cstdint>

namespace quatasc::sim::detail {

class InlinedPassSolver : public btSequentialImpulseConstraintSolver {
 public:
  /// Whether solveSingleIteration() is this class's pass for these settings (else Bullet's).
  bool writes_out_the_pass(const btContactSolverInfo& info);

  /// Extrapolate the rows' impulses after every `passes` passes (0: never, Bullet's passes;
  /// else at least 3: the rate needs the changes of the two passes before it; 1 and 2 are
  /// taken as 0, as the scene's validation refuses them).
  void set_extrapolation_every(int passes) { extrapolate_every_ = passes >= 3 ? passes : 0; }

  /// The largest extrapolation, in changes of the last pass (ρ = 0.95). At 50 a soft-spring
  /// press overshot by 8 N (AdaptivePress.QuarterStiffness; docs/performance.md).
  static constexpr double kMaxExtrapolation = 20;
  /// No extrapolation once a pass changes no row's velocity by more than this [m/s].
  static constexpr double kExtrapolationFloor = 1e-6;
  /// A step with more rows than this (joint, contact and friction rows together), or with
  /// rolling-friction rows or joint rows with their own pass counts, is not extrapolated.
  static constexpr int kMaxExtrapolatedRows = 64;

 protected:
  btScalar solveSingleIteration(int iteration, btCollisionObject** bodies, int num_bodies,
                                btPersistentManifold** manifolds, int num_manifolds, btTypedConstraint** constraints,
                                int num_constraints, const btContactSolverInfo& info, btIDebugDraw* debug) override;

 private:
  // Bit i: solver body i cannot move in this step (static, or kinematic: zero inverse mass
  // and inertia). Set at a step's first pass; bodies from the 65th on count as moving.
  void find_fixed_bodies();
  bool moves(int body) const { return body >= 64 || !((fixed_ >> body) & 1); }

  // After the pass `iteration`, where it did not end the step: keeps the impulses of the two
  // passes before each scheduled extrapolation and, every extrapolate_every_ passes,
  // extrapolates them where it is due.
  void extrapolate_after(int iteration, const btContactSolverInfo& info, double residual);
  // The joint, contact and friction rows' impulses, in that order, into `impulses`; their
  // count, or −1 (nothing written past kMaxExtrapolatedRows) if there are more rows.
  int gather_impulses(double* impulses) const;

  std::uint64_t fixed_ = 0;
  int extrapolate_every_ = 0;
  // The rows' impulses after the two passes before the next scheduled extrapolation (joint
  // rows, then contact rows, then friction rows, in their pools' order).
  double last_[kMaxExtrapolatedRows] = {}, before_last_[kMaxExtrapolatedRows] = {};
};

}  // namespace quatasc::sim::detail
