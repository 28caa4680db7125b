#include "inlined_pass_solver.hpp"

#include <LinearMath/btQuickprof.h>
#include <emmintrin.h>

#include <algorithm>
#include <cstdint>

namespace quatasc::sim::detail {
namespace {

// The rows' arithmetic, as Bullet 3.24's scalar row functions do it: the same operations
// in the same order (a product's operands may be swapped, which does not change it), two
// at a time in SSE2 registers where two are independent. Any reassociation, fused
// multiply-add or precomputed reciprocal would change the last bits.

// (v.x, v.y) and (a.z, b.z).
inline __m128d xy(const btVector3& v) { return _mm_loadu_pd(v.m_floats); }
inline __m128d zz(const btVector3& a, const btVector3& b) {
  return _mm_loadh_pd(_mm_load_sd(&a.m_floats[2]), &b.m_floats[2]);
}

// (n·u + r·w) with each dot product summed x, y, z in order, as btVector3::dot.
inline double sum_of_dots(const btVector3& n, const btVector3& u, const btVector3& r, const btVector3& w) {
  const __m128d nu = _mm_mul_pd(xy(n), xy(u)), rw = _mm_mul_pd(xy(r), xy(w));
  const __m128d xy_sums = _mm_add_pd(_mm_unpacklo_pd(nu, rw), _mm_unpackhi_pd(nu, rw));
  const __m128d dots = _mm_add_pd(xy_sums, _mm_mul_pd(zz(n, r), zz(u, w)));
  return _mm_cvtsd_f64(_mm_add_sd(dots, _mm_unpackhi_pd(dots, dots)));
}

// A row's two bodies, and whether each can move in this step. One that cannot (a static
// body, which Bullet's solver never changes, or a kinematic one, whose zero inverse mass and
// inertia make every impulse on it add exactly +0) keeps its velocity changes at +0 in
// every pass: its dot products are ±0 and its impulses change nothing, so they are left
// out. The one operation that could tell: a ±0 subtracted from an impulse change that is
// itself exactly zero, which can only flip the sign of a zero (the runs' fingerprints and
// InlinedPassSolver.* show the same bits).
struct RowBodies {
  btSolverBody& a;
  btSolverBody& b;
  bool a_moves, b_moves;
};

// The impulse change that makes the row's velocity its target, from the rows' current
// body velocity changes: rhs − λ·cfm − (J_A·Δv_A)/(JM⁻¹Jᵀ) − (J_B·Δv_B)/(JM⁻¹Jᵀ).
inline double unclamped_impulse_change(const RowBodies& rb, const btSolverConstraint& c) {
  double delta = c.m_rhs - double(c.m_appliedImpulse) * c.m_cfm;
  if (rb.a_moves)
    delta -= sum_of_dots(c.m_contactNormal1, rb.a.m_deltaLinearVelocity, c.m_relpos1CrossNormal,
                         rb.a.m_deltaAngularVelocity) *
             c.m_jacDiagABInv;
  if (rb.b_moves)
    delta -= sum_of_dots(c.m_contactNormal2, rb.b.m_deltaLinearVelocity, c.m_relpos2CrossNormal,
                         rb.b.m_deltaAngularVelocity) *
             c.m_jacDiagABInv;
  return delta;
}

// btSolverBody::internalApplyImpulse(normal·M⁻¹, angular, delta): Δv += ((n·m⁻¹)·δ)·f_lin,
// Δω += angular·(δ·f_ang).
inline void apply_to(btSolverBody& body, const btVector3& normal, const btVector3& angular, double delta) {
  const __m128d d = _mm_set1_pd(delta);
  const double* n = normal.m_floats;
  const double* m = body.m_invMass.m_floats;
  const double* fl = body.m_linearFactor.m_floats;
  const double* fa = body.m_angularFactor.m_floats;
  const double* w = angular.m_floats;
  double* v = body.m_deltaLinearVelocity.m_floats;
  double* o = body.m_deltaAngularVelocity.m_floats;
  _mm_storeu_pd(v, _mm_add_pd(_mm_loadu_pd(v), _mm_mul_pd(_mm_mul_pd(_mm_mul_pd(_mm_loadu_pd(n), _mm_loadu_pd(m)), d),
                                                          _mm_loadu_pd(fl))));
  v[2] = v[2] + n[2] * m[2] * delta * fl[2];
  _mm_storeu_pd(o, _mm_add_pd(_mm_loadu_pd(o), _mm_mul_pd(_mm_loadu_pd(w), _mm_mul_pd(d, _mm_loadu_pd(fa)))));
  o[2] = o[2] + w[2] * (delta * fa[2]);
}

// Applies the row's impulse change to both bodies and returns the row's velocity change
// (Bullet's residual of the row).
inline double apply(const RowBodies& rb, const btSolverConstraint& c, double delta) {
  if (rb.a_moves) apply_to(rb.a, c.m_contactNormal1, c.m_angularComponentA, delta);
  if (rb.b_moves) apply_to(rb.b, c.m_contactNormal2, c.m_angularComponentB, delta);
  return delta * (1. / c.m_jacDiagABInv);
}

// A row's impulse kept within [lower, upper] (kUpper: joints, friction) or at least lower
// (a contact's normal: it pushes, never pulls; Bullet's lower-limit row ignores the upper).
template <bool kUpper>
inline double row(const RowBodies& rb, const btSolverConstraint& c) {
  double delta = unclamped_impulse_change(rb, c);
  const double sum = double(c.m_appliedImpulse) + delta;
  if (sum < c.m_lowerLimit) {
    delta = c.m_lowerLimit - c.m_appliedImpulse;
    c.m_appliedImpulse = c.m_lowerLimit;
  } else if (kUpper && sum > c.m_upperLimit) {
    delta = c.m_upperLimit - c.m_appliedImpulse;
    c.m_appliedImpulse = c.m_upperLimit;
  } else {
    c.m_appliedImpulse = sum;
  }
  return apply(rb, c, delta);
}
inline double bounded_row(const RowBodies& rb, const btSolverConstraint& c) { return row<true>(rb, c); }
inline double pushing_row(const RowBodies& rb, const btSolverConstraint& c) { return row<false>(rb, c); }

// Bullet's residual: the largest squared row velocity change (its btMax, NaN included).
inline void keep_largest(double& residual, double row_change) {
  const double squared = row_change * row_change;
  residual = residual > squared ? residual : squared;
}

}  // namespace

bool InlinedPassSolver::writes_out_the_pass(const btContactSolverInfo& info) {
  return !(info.m_solverMode & SOLVER_RANDMIZE_ORDER) &&
         !(info.m_solverMode & SOLVER_INTERLEAVE_CONTACT_AND_FRICTION_CONSTRAINTS) &&
         m_resolveSingleConstraintRowGeneric == getScalarConstraintRowSolverGeneric() &&
         m_resolveSingleConstraintRowLowerLimit == getScalarConstraintRowSolverLowerLimit();
}

btScalar InlinedPassSolver::solveSingleIteration(int iteration, btCollisionObject** bodies, int num_bodies,
                                                 btPersistentManifold** manifolds, int num_manifolds,
                                                 btTypedConstraint** constraints, int num_constraints,
                                                 const btContactSolverInfo& info, btIDebugDraw* debug) {
  if (!writes_out_the_pass(info))
    return btSequentialImpulseConstraintSolver::solveSingleIteration(
        iteration, bodies, num_bodies, manifolds, num_manifolds, constraints, num_constraints, info, debug);
  BT_PROFILE("solveSingleIteration");  // the zone Bullet's pass opens (quatasc-run-profile's table)
  double residual = 0;
  btAlignedObjectArray<btSolverBody>& body = m_tmpSolverBodyPool;
  if (iteration == 0) find_fixed_bodies();  // the bodies are set for the step's passes
  const auto bodies_of = [&](const btSolverConstraint& row) {
    return RowBodies{body[row.m_solverBodyIdA], body[row.m_solverBodyIdB], moves(row.m_solverBodyIdA),
                     moves(row.m_solverBodyIdB)};
  };

  const int num_joint_rows = m_tmpSolverNonContactConstraintPool.size();
  for (int j = 0; j < num_joint_rows; ++j) {
    const btSolverConstraint& row = m_tmpSolverNonContactConstraintPool[m_orderNonContactConstraintPool[j]];
    if (iteration < row.m_overrideNumSolverIterations) keep_largest(residual, bounded_row(bodies_of(row), row));
  }
  if (iteration >= info.m_numIterations) return residual;

  for (int j = 0; j < num_constraints; ++j) {
    btTypedConstraint& constraint = *constraints[j];
    if (!constraint.isEnabled()) continue;
    const int a = getOrInitSolverBody(constraint.getRigidBodyA(), info.m_timeStep);
    const int b = getOrInitSolverBody(constraint.getRigidBodyB(), info.m_timeStep);
    constraint.solveConstraintObsolete(body[a], body[b], info.m_timeStep);
  }

  const int num_contact_rows = m_tmpSolverContactConstraintPool.size();
  for (int j = 0; j < num_contact_rows; ++j) {
    const btSolverConstraint& row = m_tmpSolverContactConstraintPool[m_orderTmpConstraintPool[j]];
    keep_largest(residual, pushing_row(bodies_of(row), row));
  }

  const int num_friction_rows = m_tmpSolverContactFrictionConstraintPool.size();
  for (int j = 0; j < num_friction_rows; ++j) {
    btSolverConstraint& row = m_tmpSolverContactFrictionConstraintPool[m_orderFrictionConstraintPool[j]];
    const double normal_impulse = m_tmpSolverContactConstraintPool[row.m_frictionIndex].m_appliedImpulse;
    if (normal_impulse > 0) {
      row.m_lowerLimit = -(row.m_friction * normal_impulse);
      row.m_upperLimit = row.m_friction * normal_impulse;
      keep_largest(residual, bounded_row(bodies_of(row), row));
    }
  }

  const int num_rolling_rows = m_tmpSolverContactRollingFrictionConstraintPool.size();
  for (int j = 0; j < num_rolling_rows; ++j) {
    btSolverConstraint& row = m_tmpSolverContactRollingFrictionConstraintPool[j];
    const double normal_impulse = m_tmpSolverContactConstraintPool[row.m_frictionIndex].m_appliedImpulse;
    if (normal_impulse > 0) {
      double limit = row.m_friction * normal_impulse;
      if (limit > row.m_friction) limit = row.m_friction;
      row.m_lowerLimit = -limit;
      row.m_upperLimit = limit;
      keep_largest(residual, bounded_row(bodies_of(row), row));
    }
  }
  if (extrapolate_every_ > 0 && residual > info.m_leastSquaresResidualThreshold)
    extrapolate_after(iteration, info, residual);
  return residual;
}

int InlinedPassSolver::gather_impulses(double* impulses) const {
  const btAlignedObjectArray<btSolverConstraint>* pools[] = {&m_tmpSolverNonContactConstraintPool,
                                                             &m_tmpSolverContactConstraintPool,
                                                             &m_tmpSolverContactFrictionConstraintPool};
  int n = 0;
  for (const btAlignedObjectArray<btSolverConstraint>* pool : pools) {
    const int size = pool->size();
    if (n + size > kMaxExtrapolatedRows) return -1;
    for (int i = 0; i < size; ++i) impulses[n++] = (*pool)[i].m_appliedImpulse;
  }
  return n;
}

void InlinedPassSolver::extrapolate_after(int iteration, const btContactSolverInfo& info, double residual) {
  // Due after passes every−1, 2·every−1, …, from the third pass on (the rate needs two
  // changes), with at least `every` passes left after it to check and correct it, and only
  // while a pass still changes a row's velocity by more than kExtrapolationFloor: below it
  // the changes are too small for their rate to mean anything (a solver run without a stop
  // would otherwise extrapolate rounding, and drift). An extrapolation after pass k reads the
  // impulses after passes k−2, k−1 and k, so only those two passes before it keep theirs
  // (every ≥ 3: the two come after the last extrapolation).
  const int every = extrapolate_every_;
  const int phase = (iteration + 1) % every;  // 0: due now; every − 1: next pass; every − 2: the one after
  if (m_tmpSolverContactRollingFrictionConstraintPool.size() > 0) return;
  if (phase == every - 2) {
    gather_impulses(before_last_);
    return;
  }
  if (phase == every - 1) {
    gather_impulses(last_);
    return;
  }
  if (phase != 0) return;
  const bool due = iteration >= 2 && iteration + every < info.m_numIterations &&
                   residual > kExtrapolationFloor * kExtrapolationFloor;
  if (!due) return;
  btAlignedObjectArray<btSolverConstraint>& joints = m_tmpSolverNonContactConstraintPool;
  btAlignedObjectArray<btSolverConstraint>& contacts = m_tmpSolverContactConstraintPool;
  btAlignedObjectArray<btSolverConstraint>& frictions = m_tmpSolverContactFrictionConstraintPool;
  const int num_joints = joints.size(), num_contacts = contacts.size();
  for (int j = 0; j < num_joints; ++j)  // every joint row runs the solver's passes (none with its own count)
    if (joints[j].m_overrideNumSolverIterations != info.m_numIterations) return;
  double now[kMaxExtrapolatedRows];
  const int n = gather_impulses(now);
  if (n < 0) return;

  double along = 0, before = 0;
  for (int i = 0; i < n; ++i) {
    const double change = now[i] - last_[i], change_before = last_[i] - before_last_[i];
    along += change * change_before;
    before += change_before * change_before;
  }
  const double rate = before > 0 ? along / before : 0;
  if (!(rate > 0 && rate < 1)) return;
  const double factor = std::min(rate / (1 - rate), kMaxExtrapolation);
  btAlignedObjectArray<btSolverBody>& body = m_tmpSolverBodyPool;
  for (int i = 0; i < n; ++i) {
    btSolverConstraint& c = i < num_joints                  ? joints[i]
                            : i < num_joints + num_contacts ? contacts[i - num_joints]
                                                            : frictions[i - num_joints - num_contacts];
    double target = now[i] + factor * (now[i] - last_[i]);
    if (i < num_joints) {
      target = std::clamp(target, double(c.m_lowerLimit), double(c.m_upperLimit));
    } else if (i < num_joints + num_contacts) {
      target = std::max(target, double(c.m_lowerLimit));  // a contact pushes, never pulls
    } else {
      // The friction limit from the normal's impulse as it now is (the contact rows came
      // first); a row whose contact does not push is one the pass leaves as it is.
      const double normal = contacts[c.m_frictionIndex].m_appliedImpulse;
      if (!(normal > 0)) continue;
      target = std::clamp(target, -(c.m_friction * normal), c.m_friction * normal);
    }
    const RowBodies rb{body[c.m_solverBodyIdA], body[c.m_solverBodyIdB], moves(c.m_solverBodyIdA),
                       moves(c.m_solverBodyIdB)};
    apply(rb, c, target - c.m_appliedImpulse);
    c.m_appliedImpulse = target;
  }
}

void InlinedPassSolver::find_fixed_bodies() {
  fixed_ = 0;
  const int n = std::min(m_tmpSolverBodyPool.size(), 64);
  for (int i = 0; i < n; ++i) {
    const btSolverBody& body = m_tmpSolverBodyPool[i];
    bool fixed = body.m_originalBody == nullptr;
    if (!fixed && body.m_invMass.isZero()) {
      const btMatrix3x3& I = body.m_originalBody->getInvInertiaTensorWorld();
      fixed = I.getRow(0).isZero() && I.getRow(1).isZero() && I.getRow(2).isZero();
    }
    if (fixed) fixed_ |= std::uint64_t{1} << i;
  }
}

}  // namespace quatasc::sim::detail
