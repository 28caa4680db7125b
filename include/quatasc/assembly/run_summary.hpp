#pragma once
/// \file
/// Metrics of one assembly run: accumulated per control sample without allocation
/// (storage reserved at configuration), summarised at the end, written as summary.json.
/// The same record is one row of `quatasc-bench compare`'s compare.csv.

#include <quatasc/qp/problem.hpp>

#include <array>
#include <limits>
#include <string>
#include <vector>

namespace quatasc::assembly {

/// Median, 99th percentile and maximum of a sample of timings [µs].
struct TimingStats {
  double median = 0.0;
  double p99 = 0.0;
  double max = 0.0;
};
/// Order statistics of `values` (sorted in place). Zero for an empty sample.
TimingStats timing_stats(std::vector<double>& values);

/// What one run of the assembly produced.
struct RunSummary {
  // Identification of the run (the cell of a comparison and its uncertainty draw).
  std::string task;
  std::string solver;
  std::string weighting;
  std::string representation;
  std::uint64_t seed = 0;
  double uncertainty_scale = 1.0;  ///< RunOptions::uncertainty_scale of the draw
  /// The truth of the run that the controller did not know (drawn or given).
  struct Truth {
    double case_dx_mm = 0.0, case_dy_mm = 0.0, case_dyaw_deg = 0.0;     ///< case pose error, in C
    double case_roll_deg = 0.0, case_pitch_deg = 0.0;                   ///< case tilt
    double grasp_dx_mm = 0.0, grasp_dy_mm = 0.0, grasp_dyaw_deg = 0.0;  ///< grasp error, in G
    /// The drawn sensor bias (force [N]; torque [N m]), on top of the scene's fixed one.
    std::array<double, 6> sensor_bias{};
  } truth;

  bool success = false;
  std::string reason;                   ///< "inserted", "timeout in state 'search'", ...
  std::vector<std::string> states;      ///< visited states in order
  std::vector<double> time_in_state_s;  ///< parallel to `states`
  double cycle_time_s = 0.0;            ///< from start to the end of the last state
  double peak_force_N = 0.0;            ///< max |f| of the measured contact force
  double insertion_depth_mm = 0.0;      ///< ground truth at the end (full insertion = scene's value)
  double full_depth_mm = 0.0;           ///< the scene's full insertion depth
  double final_tilt_deg = 0.0;          ///< ground truth: angle between button and hole axes
  double max_qdot_ratio = 0.0;          ///< max over samples and joints of |q̇_i| / q̇_max,i
  double max_qdot_jump = 0.0;           ///< max over samples of ‖q̇(k) − q̇(k−1)‖_∞ [rad/s]
  /// min over samples and joints with finite limits of min(q_i − lower_i, upper_i − q_i)
  /// [rad]: how near the run came to a joint limit (+inf for a robot without limits).
  double min_joint_limit_distance_rad = std::numeric_limits<double>::infinity();
  /// min over samples of √det(A Aᵀ) of the active task rows (controller::task_manipulability);
  /// NaN if no sample reported one.
  double min_manipulability = std::numeric_limits<double>::quiet_NaN();
  // The integrals below (motion, ∫KE, ∫|ω|) cover the run's commanded periods
  // [t_k, t_k + h], k = 0 … K−1, one per sample: the motion q_{k+1} − q_k of each (the last
  // one closed by the state measured after the loop), and KE and ω as left Riemann sums,
  // each period at the state (q_k, q̇_k) measured at its start, where the controller's
  // kinematics of the sample already are (assembly.hpp, SummaryMetrics).
  std::vector<double> motion_joint;     ///< Σ|Δq_i| per joint [rad]
  double motion_base_rad = 0.0;         ///< the joints before the wrist (IRB140: 1–3; Panda: 1–4)
  double motion_wrist_rad = 0.0;        ///< the wrist, the last three joints (IRB140: 4–6; Panda: 5–7)
  double kinetic_energy_J = 0.0;        ///< ∫ ½ q̇ᵀ M(q) q̇ dt  [J·s] ≈ Σ_k ½ q̇_kᵀ M(q_k) q̇_k h
  double redundant_rotation_rad = 0.0;  ///< ∫ |ω about the button axis| dt ≈ Σ_k |ω_k| h
  /// The same motion and ∫KE dt over the window of RunOptions::window_begin … window_end
  /// (samples from the first one in the begin state up to, not including, the first one
  /// in the end state). NaN when the run never reached the end state after the begin
  /// state: the run is then missing for these metrics.
  double window_motion_base_rad = std::numeric_limits<double>::quiet_NaN();
  double window_motion_wrist_rad = std::numeric_limits<double>::quiet_NaN();
  double window_kinetic_energy_J = std::numeric_limits<double>::quiet_NaN();
  bool joint_limits_respected = true;
  bool velocity_limits_respected = true;
  TimingStats step_time_us;                              ///< one controller step (loop closure + rows + QP)
  TimingStats solve_time_us;                             ///< the QP solve alone
  std::array<int, qp::kNumStatuses> qp_status_counts{};  ///< indexed by qp::Status
  int qp_not_solved = 0;
  int samples = 0;

  // Fault handling (issue 8).
  /// The first detected sensor fault: what, in which state, when ("" if none), e.g.
  /// "sensor fault: stale reading (time stamp not advanced for 3 samples) in state 'search'
  /// at t = 3.008 s (sample 752)". A detected fault ends the run in the safe stop.
  std::string fault;
  double fault_time_s = -1.0;        ///< time of that fault [s]; −1 if none
  int fault_sample = -1;             ///< its control sample; −1 if none
  bool stopped_at_max_time = false;  ///< the run was cut at RunOptions::max_time
  int injected_sensor_samples = 0;   ///< samples whose reading fault injection corrupted
  int injected_solver_samples = 0;   ///< samples whose QP solves fault injection forced to fail

  /// The robot and sensor link of a run over the network (issue 17); summary.json's
  /// `link`, absent for a simulated run (present false).
  struct Link {
    bool present = false;
    std::uint64_t received = 0;          ///< robot messages accepted
    std::uint64_t skipped = 0;           ///< of them passed over: a newer one was already waiting (the PC was behind)
    std::uint64_t lost = 0;              ///< robot sequence numbers skipped
    std::uint64_t late = 0;              ///< robot messages > 1.5 periods after the previous
    std::uint64_t out_of_order = 0;      ///< robot messages dropped: seqno not after the last
    std::uint64_t rejected = 0;          ///< robot datagrams dropped: wrong peer or malformed
    std::uint64_t answers = 0;           ///< answers sent (speed references)
    std::uint64_t holds = 0;             ///< zero-speed holds sent while the robot was silent
    std::uint64_t deadline_misses = 0;   ///< answers sent more than one period after their message
    double loop_latency_worst_ms = 0.0;  ///< robot message received → answer sent [ms]
    double loop_latency_p99_ms = 0.0;
    double loop_latency_median_ms = 0.0;
    std::uint64_t sensor_received = 0;  ///< RDT records accepted
    std::uint64_t sensor_lost = 0;      ///< RDT sequence numbers skipped
    std::uint64_t sensor_rejected = 0;  ///< RDT datagrams dropped (peer, size, order)
  } link;
};

/// Index of the first wrist joint of an arm with `num_joints` joints: the wrist is the
/// last three joints (a robot of three joints or fewer has no wrist: all are base joints).
Eigen::Index wrist_begin(Eigen::Index num_joints);

/// Accumulates the per-sample metrics of a run. configure() allocates; add_sample() does not.
class MetricsAccumulator {
 public:
  /// `velocity_limits` and position limits per joint; storage for `max_samples` timings.
  /// Clears the window (see set_window).
  void configure(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper, const Eigen::VectorXd& velocity_limits,
                 int max_samples);
  /// The window of the window_* metrics, by state index: it opens at the first sample in
  /// `begin_state` and closes at the first later sample in `end_state`. −1 (a state the
  /// task does not have) means no window: the window metrics stay NaN.
  void set_window(int begin_state, int end_state);
  /// One control sample of length h [s] in state `state` (index): q measured at its start,
  /// commanded q̇, ½q̇ᵀM(q)q̇ [J] over the sample, |contact force| [N], ω about the
  /// redundant axis [rad/s], step and solve time [µs]. The motion q_k − q_{k−1} is the
  /// previous sample's: it counts toward the window if that sample was inside it.
  void add_sample(double h, int state, const Eigen::VectorXd& q, const Eigen::VectorXd& qdot_command,
                  double kinetic_energy, double contact_force, double redundant_omega, double step_time_us,
                  double solve_time_us, qp::Status status);
  /// The manipulability of the active task rows at the sample just added (no allocation).
  void add_manipulability(double manipulability);
  /// q measured after the last sample's command (once, after the run's last add_sample):
  /// closes that sample's motion q_K − q_{K−1}, which no later sample shows. A no-op before
  /// any sample or when called again. No allocation.
  void add_final_state(const Eigen::VectorXd& q);
  /// Writes the accumulated metrics into `summary` (allocates; call once at the end).
  void finish(RunSummary& summary);

 private:
  Eigen::VectorXd lower_, upper_, vmax_, q_prev_, qdot_prev_, motion_;
  Eigen::Index first_wrist_joint_ = 0;  // joints from it on count as wrist motion
  std::vector<double> step_us_, solve_us_;
  bool have_prev_ = false;
  RunSummary partial_;
  // The window: its states, where the run is relative to it, and its sums.
  enum class WindowPhase { kBefore, kInside, kAfter };
  int window_begin_ = -1, window_end_ = -1;
  WindowPhase window_phase_ = WindowPhase::kBefore;
  bool previous_in_window_ = false;  // the sample that produced the motion q_k − q_{k−1}
  double window_base_ = 0.0, window_wrist_ = 0.0, window_kinetic_ = 0.0;
};

/// summary.json of one run.
std::string to_json(const RunSummary& summary);
/// Writes to_json(summary) to `path`; throws std::runtime_error naming the path on failure.
void write_summary_json(const RunSummary& summary, const std::string& path);

/// JSON string literal of `text` (quotes and escapes).
std::string json_quote(const std::string& text);

}  // namespace quatasc::assembly
