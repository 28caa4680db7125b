#pragma once
/// \file
/// Position loop closure (paper eqs. 4–7): given the world pose of o2 reached through the
/// robot, X_W_o2 = X_W_flange(q) · X_flange_o2, and the fixed X_W_o1, find χf with
///   X_W_o1 · T(χf) = X_W_o2.
///
/// Iteration, from the coordinates already in ChainData (the previous sample's, so one or
/// two iterations suffice):
///  1. Q from the orientation part: with χ̄f (all coordinates but Q) fixed,
///     R(Q) = R_W_beforeᵀ · R_W_o2 · R_afterᵀ, where R_W_before is the frame before the
///     QuaternionJoint and R_after the rotation from the frame after it to o2.
///  2. T_err (eq. 6): t_err = p_W_o2(target) − p_W_o2(χf), a_err = log(R_target R(χf)ᵀ)
///     (world axis–angle); stop when ‖[t_err; a_err]‖ ≤ tolerance.
///  3. Eq. (7): least squares J Δ = [t_err; a_err] with J the Jacobian columns of χ̄f;
///     χ̄f += Δ; back to 1.
/// By default (`quaternion_columns`) the three columns of Q are kept in the least-squares
/// problem as free unknowns whose step is discarded (step 1 re-closes Q exactly). Without
/// them, the orientation change that a rotation coordinate before Q causes is penalised
/// although Q would absorb it, and the iteration converges only linearly; with them each
/// step is a Newton step of the whole loop followed by the exact Q update. Both variants
/// are tested (tests/chain/loop_closure_test.cpp).
///
/// Cost. For a chain of three translations and a quaternion (jacobian_structure.hpp) with
/// `quaternion_columns`, J_f is square and never singular, and the least-squares step of 3.
/// is J_f⁻¹ e through its blocks instead of the normal equations (the same step up to the
/// damping μ, which only matters at a singularity). After Q's update and after a step only
/// the frames that moved are recomputed (kinematics.hpp, update_kinematics_from). When every
/// scalar coordinate is a translation a step turns no frame: then only the translations are
/// updated (update_translations_from), and a_err, whose inputs are all rotations, is kept
/// from before the step; both are what the full recomputation gives, bit for bit
/// (`translation_steps`; tests/chain/loop_closure_fast_test.cpp).
///
/// close_loop does not allocate and does not throw; a non-finite target leaves data.chi
/// unchanged and returns kNonFiniteInput.

#include <quatasc/chain/kinematics.hpp>

namespace quatasc::chain {

struct LoopClosureSettings {
  /// Stop when ‖[t_err; a_err]‖₂ ≤ tolerance [m, rad mixed as in eq. (7)].
  double tolerance = 1e-11;
  /// Least-squares updates at most.
  int max_iterations = 50;
  /// Tikhonov damping μ of the normal equations (JᵀJ + μ I) Δ = Jᵀ e; keeps the step finite
  /// at a chain singularity (the Euler representation at θ = 0).
  double damping = 1e-12;
  /// Largest ‖Δ‖₂ of one step; longer steps are scaled down (far starts).
  double max_step = 0.5;
  /// Keep Q's columns in the least-squares problem (see file comment).
  bool quaternion_columns = true;
  /// For a chain whose scalar coordinates are all translations (ChainData::
  /// translation_scalars_only), let a step update only the frames' translations and keep
  /// a_err, since no rotation changes (see file comment). false recomputes every frame
  /// after Q's and the whole error, as for any chain: the tests compare the two.
  bool translation_steps = true;
};

enum class LoopClosureStatus {
  kConverged,       ///< residual ≤ tolerance
  kIterationLimit,  ///< max_iterations reached; data.chi holds the last iterate
  kNonFiniteInput,  ///< target pose not finite; data.chi left unchanged
};

const char* to_string(LoopClosureStatus status);

struct LoopClosureResult {
  LoopClosureStatus status = LoopClosureStatus::kIterationLimit;
  /// Least-squares updates performed (0 when the warm start already closed the loop).
  int iterations = 0;
  /// Final ‖[t_err; a_err]‖₂.
  double residual = 0.0;
  bool converged() const { return status == LoopClosureStatus::kConverged; }
};

/// Solves the loop for data.chi, starting from data.chi. On return the kinematics and
/// data.J_f are up to date at the returned coordinates. No allocation, no throw.
LoopClosureResult close_loop(const FeatureChain& chain, ChainData& data, const Eigen::Isometry3d& X_W_o2,
                             const LoopClosureSettings& settings = LoopClosureSettings());

/// Closing error [t_err; a_err] (eq. 6) of the current data (after update_kinematics)
/// against a target pose of o2 in W. No allocation.
Vector6d closure_error(const ChainData& data, const Eigen::Isometry3d& X_W_o2);

}  // namespace quatasc::chain
