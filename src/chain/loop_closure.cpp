/// \file
/// Position loop closure, eqs. (4)–(7) (see quatasc/chain/loop_closure.hpp).

#include <quatasc/chain/loop_closure.hpp>

#include <quatasc/chain/jacobian_structure.hpp>
#include <quatasc/geometry/quaternion.hpp>

#include <cmath>
#include <limits>

namespace quatasc::chain {

const char* to_string(LoopClosureStatus status) {
  switch (status) {
    case LoopClosureStatus::kConverged: return "converged";
    case LoopClosureStatus::kIterationLimit: return "iteration_limit";
    case LoopClosureStatus::kNonFiniteInput: return "non_finite_input";
  }
  return "?";
}

namespace {

// a_err of eq. (6): R_target = exp([a_err]×) R_chain, the world-frame rotation still missing.
Eigen::Vector3d rotation_error(const ChainData& data, const Eigen::Matrix3d& R_W_o2) {
  return geometry::rotation_log(R_W_o2 * data.X_W_frame.back().linear().transpose());
}

}  // namespace

Vector6d closure_error(const ChainData& data, const Eigen::Isometry3d& X_W_o2) {
  Vector6d e;
  const Eigen::Isometry3d& X_W_end = data.X_W_frame.back();  // = data.X_W_o2 after update_kinematics
  e.head<3>() = X_W_o2.translation() - X_W_end.translation();
  e.tail<3>() = rotation_error(data, X_W_o2.linear());
  return e;
}

namespace {

// Step 1 of the iteration: the feature quaternion that closes the orientation loop with
// the other coordinates held (R_W_o2 = R_W_before R(Q) R_after). Kinematics must be current.
void close_orientation(const FeatureChain& chain, ChainData& data, const Eigen::Matrix3d& R_W_o2) {
  const std::size_t i = static_cast<std::size_t>(chain.feature_quaternion());
  const Eigen::Matrix3d& R_W_before = data.X_W_frame[i].linear();
  // Rotation of the rest of the chain (after Q up to o2); it does not depend on Q. (From the
  // primitives alone it would spare the frames after Q before Q is known, but it differs
  // from this product in the last bits, and the contact simulation's figures with it.)
  const Eigen::Matrix3d R_after = data.X_W_frame[i + 1].linear().transpose() * data.X_W_frame.back().linear();
  const Eigen::Matrix3d R_Q = R_W_before.transpose() * R_W_o2 * R_after.transpose();
  Eigen::Quaterniond Q(R_Q);
  Q.normalize();
  // Keep the sign continuous with the previous sample (Q ≡ −Q): logs stay smooth.
  if (Q.coeffs().dot(data.chi.Q.coeffs()) < 0.0) Q.coeffs() = -Q.coeffs();
  data.chi.Q = Q;
}

#if defined(__FAST_MATH__) || defined(__FINITE_MATH_ONLY__) && __FINITE_MATH_ONLY__
#error "all_finite below relies on IEEE arithmetic (inf - inf is NaN): build without -ffast-math / -ffinite-math-only"
#endif

// allFinite() in one vectorised pass: x − x is 0 for every finite x and NaN for ±∞ and NaN,
// so the sum is 0 exactly when all entries are finite (Eigen's allFinite tests entry by
// entry, four instructions each: 64 for the target pose).
template <typename Derived>
bool all_finite(const Eigen::DenseBase<Derived>& m) {
  return (m.derived().array() - m.derived().array()).sum() == 0.0;
}

// The first primitive that carries a scalar coordinate (num_primitives() if none).
int first_scalar_primitive(const FeatureChain& chain) {
  for (int i = 0; i < chain.num_primitives(); ++i)
    if (chain.primitives()[static_cast<std::size_t>(i)].scalar_index >= 0) return i;
  return chain.num_primitives();
}

// Eq. (7) in general: least squares J Δ = e through the damped normal equations
// (JᵀJ + μ I) Δ = Jᵀ e; Q's three columns are left out when zero_column ≥ 0.
void least_squares_step(ChainData& data, const Vector6d& e, int zero_column, double damping) {
  data.J_sel = data.J_f;
  if (zero_column >= 0) data.J_sel.middleCols<3>(zero_column).setZero();
  data.normal_matrix.noalias() = data.J_sel.transpose() * data.J_sel;
  data.normal_matrix.diagonal().array() += damping;
  data.rhs.noalias() = data.J_sel.transpose() * e;
  data.ldlt.compute(data.normal_matrix);
  data.step = data.ldlt.solve(data.rhs);
}

// Eq. (7): least squares J Δ = [t_err; a_err] (the structured inverse reads the frames, the
// normal equations need J_f), Δ limited to max_step, added to the scalar coordinates. The
// frames are left for the caller to update.
void step_scalars(const FeatureChain& chain, ChainData& data, const Vector6d& e, const LoopClosureSettings& settings,
                  bool structured, int zero_column) {
  StructuredInverse inverse;
  if (structured && structured_inverse(chain, data.layout, data, inverse)) {
    apply_structured_inverse(data.layout, inverse, e, data.step);
  } else {
    update_jacobian(chain, data);
    least_squares_step(data, e, zero_column, settings.damping);
  }
  const double length = data.step.norm();
  if (length > settings.max_step) data.step *= settings.max_step / length;
  for (const Primitive& p : chain.primitives()) {
    // Q's own step is discarded: step 1 re-closes the orientation exactly.
    if (p.scalar_index >= 0) data.chi.scalars[p.scalar_index] += data.step[p.velocity_index];
  }
}

}  // namespace

LoopClosureResult close_loop(const FeatureChain& chain, ChainData& data, const Eigen::Isometry3d& X_W_o2,
                             const LoopClosureSettings& settings) {
  LoopClosureResult result;
  if (!all_finite(X_W_o2.matrix())) {
    result.status = LoopClosureStatus::kNonFiniteInput;
    result.residual = std::numeric_limits<double>::infinity();
    return result;
  }
  data.chi_backup.scalars = data.chi.scalars;
  data.chi_backup.Q = data.chi.Q;
  if (!all_finite(data.chi.scalars) || !all_finite(data.chi.Q.coeffs())) {
    // A corrupted warm start (should not happen): restart from the declared values.
    data.chi.scalars.setZero();
    data.chi.Q = Eigen::Quaterniond::Identity();
  }
  const bool has_Q = chain.has_feature_quaternion();
  const int qcol = has_Q ? chain.primitives()[static_cast<std::size_t>(chain.feature_quaternion())].velocity_index : -1;
  const int n = chain.num_velocities();

  // Frames before these primitives do not change in the iteration: only the rest is
  // recomputed after Q's update and after a step of the scalar coordinates.
  const int q_primitive = has_Q ? chain.feature_quaternion() : 0;
  const int first_scalar = first_scalar_primitive(chain);
  // J_f is square and has the form of jacobian_structure.hpp: the Newton step is J_f⁻¹ e by
  // blocks (the normal equations' damping μ is needed only at a singularity, which this
  // form does not have).
  const bool structured = data.layout.translations_and_quaternion && settings.quaternion_columns;
  data.X_W_frame[0] = chain.X_W_o1();
  update_frames_from(chain, data, 0);  // the named copies are made once, at the end
  // When every scalar coordinate is a translation a step leaves all rotations as they were
  // (bit for bit), so Q, once closed, stays closed, and so does a_err (its inputs are the
  // target's and the chain end's rotations).
  const bool translations_only = data.translation_scalars_only;
  const bool translation_steps = translations_only && settings.translation_steps;
  bool orientation_closed = false;
  bool rotation_error_current = false;
  Vector6d e;
  for (;;) {
    if (has_Q && !orientation_closed) {
      close_orientation(chain, data, X_W_o2.linear());
      update_frames_from(chain, data, q_primitive);
      orientation_closed = true;
      rotation_error_current = false;
    }
    e.head<3>() = X_W_o2.translation() - data.X_W_frame.back().translation();
    if (!rotation_error_current) e.tail<3>() = rotation_error(data, X_W_o2.linear());
    result.residual = e.norm();
    if (!std::isfinite(result.residual)) break;
    if (result.residual <= settings.tolerance) {
      result.status = LoopClosureStatus::kConverged;
      break;
    }
    if (result.iterations >= settings.max_iterations || n == 0) break;

    step_scalars(chain, data, e, settings, structured, has_Q && !settings.quaternion_columns ? qcol : -1);
    if (translation_steps) {
      update_translations_from(chain, data, first_scalar);
    } else {
      update_frames_from(chain, data, first_scalar);
    }
    orientation_closed = orientation_closed && translations_only;
    rotation_error_current = translation_steps;
    ++result.iterations;
  }

  if (!all_finite(data.chi.scalars) || !all_finite(data.chi.Q.coeffs()) || !std::isfinite(result.residual)) {
    data.chi.scalars = data.chi_backup.scalars;
    data.chi.Q = data.chi_backup.Q;
    update_kinematics(chain, data);
    result.status = LoopClosureStatus::kIterationLimit;
    result.residual = closure_error(data, X_W_o2).norm();
  }
  update_named_frames(chain, data);
  update_jacobian(chain, data);
  return result;
}

}  // namespace quatasc::chain
