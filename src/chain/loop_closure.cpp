/// \file
/// Position loop closure, eqs. (4)–(7) (see quatasc/chain/loop_closure.hpp).

#include <quatasc/chain/loop_closure.hpp>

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

Vector6d closure_error(const ChainData& data, const Eigen::Isometry3d& X_W_o2) {
  Vector6d e;
  e.head<3>() = X_W_o2.translation() - data.X_W_o2.translation();
  // a_err: R_target = exp([a_err]×) R_chain, the world-frame rotation still missing.
  e.tail<3>() = geometry::rotation_log(X_W_o2.linear() * data.X_W_o2.linear().transpose());
  return e;
}

namespace {

// Step 1 of the iteration: the feature quaternion that closes the orientation loop with
// the other coordinates held (R_W_o2 = R_W_before R(Q) R_after). Kinematics must be current.
void close_orientation(const FeatureChain& chain, ChainData& data, const Eigen::Matrix3d& R_W_o2) {
  const std::size_t i = static_cast<std::size_t>(chain.feature_quaternion());
  const Eigen::Matrix3d& R_W_before = data.X_W_frame[i].linear();
  // Rotation of the rest of the chain (after Q up to o2); it does not depend on Q.
  const Eigen::Matrix3d R_after = data.X_W_frame[i + 1].linear().transpose() * data.X_W_o2.linear();
  const Eigen::Matrix3d R_Q = R_W_before.transpose() * R_W_o2 * R_after.transpose();
  Eigen::Quaterniond Q(R_Q);
  Q.normalize();
  // Keep the sign continuous with the previous sample (Q ≡ −Q): logs stay smooth.
  if (Q.coeffs().dot(data.chi.Q.coeffs()) < 0.0) Q.coeffs() = -Q.coeffs();
  data.chi.Q = Q;
}

}  // namespace

LoopClosureResult close_loop(const FeatureChain& chain, ChainData& data, const Eigen::Isometry3d& X_W_o2,
                             const LoopClosureSettings& settings) {
  LoopClosureResult result;
  if (!X_W_o2.matrix().allFinite()) {
    result.status = LoopClosureStatus::kNonFiniteInput;
    result.residual = std::numeric_limits<double>::infinity();
    return result;
  }
  data.chi_backup.scalars = data.chi.scalars;
  data.chi_backup.Q = data.chi.Q;
  if (!data.chi.scalars.allFinite() || !data.chi.Q.coeffs().allFinite()) {
    // A corrupted warm start (should not happen): restart from the declared values.
    data.chi.scalars.setZero();
    data.chi.Q = Eigen::Quaterniond::Identity();
  }
  const bool has_Q = chain.has_feature_quaternion();
  const int qcol = has_Q ? chain.primitives()[static_cast<std::size_t>(chain.feature_quaternion())].velocity_index : -1;
  const int n = chain.num_velocities();

  update_kinematics(chain, data);
  for (;;) {
    if (has_Q) {
      close_orientation(chain, data, X_W_o2.linear());
      update_kinematics(chain, data);
    }
    const Vector6d e = closure_error(data, X_W_o2);
    result.residual = e.norm();
    if (!std::isfinite(result.residual)) break;
    if (result.residual <= settings.tolerance) {
      result.status = LoopClosureStatus::kConverged;
      break;
    }
    if (result.iterations >= settings.max_iterations || n == 0) break;

    // Eq. (7): least squares J Δ = [t_err; a_err] through the damped normal equations.
    update_jacobian(chain, data);
    data.J_sel = data.J_f;
    if (has_Q && !settings.quaternion_columns) data.J_sel.middleCols<3>(qcol).setZero();
    data.normal_matrix.noalias() = data.J_sel.transpose() * data.J_sel;
    data.normal_matrix.diagonal().array() += settings.damping;
    data.rhs.noalias() = data.J_sel.transpose() * e;
    data.ldlt.compute(data.normal_matrix);
    data.step = data.ldlt.solve(data.rhs);
    const double length = data.step.norm();
    if (length > settings.max_step) data.step *= settings.max_step / length;
    for (const Primitive& p : chain.primitives()) {
      // Q's own step is discarded: step 1 re-closes the orientation exactly.
      if (p.scalar_index >= 0) data.chi.scalars[p.scalar_index] += data.step[p.velocity_index];
    }
    update_kinematics(chain, data);
    ++result.iterations;
  }

  if (!data.chi.scalars.allFinite() || !data.chi.Q.coeffs().allFinite() || !std::isfinite(result.residual)) {
    data.chi.scalars = data.chi_backup.scalars;
    data.chi.Q = data.chi_backup.Q;
    update_kinematics(chain, data);
    result.status = LoopClosureStatus::kIterationLimit;
    result.residual = closure_error(data, X_W_o2).norm();
  }
  update_jacobian(chain, data);
  return result;
}

}  // namespace quatasc::chain
