#pragma once
/// \file
/// Learning from repetition: the same case is assembled again and again at one pose that
/// the controller does not know. After each successful repetition, RepetitionMemory keeps
///  - the located hole: where the tip was, in the nominal f1 axes, when the task reached
///    its `located_state` (for the e-stop: 'release', the button in and flat), averaged
///    over the successful repetitions, so that the
///    next repetition corrects its nominal o1 by that offset (the start pose, every
///    reference and the guards' outputs then relate to the hole that was found);
///  - the contact height: the approach output's value when the `contact_state` (the
///    guarded search) ended, so that the next start pose is `start_clearance` above it
///    and the search is short;
///  - a feed-forward of the force-controlled motion (iterative learning control): for each
///    state and each output in force or torque mode there, the velocity the force loop
///    commanded as a function of the time in the state. The next repetition adds it to the
///    force law, ẏd = u_j(t) + K (F − F_d), so that the loop only corrects. The update is
///    u_{j+1} = Q(u_j + γ e_j), e_j the force loop's part K (F − F_d) of repetition j, Q a
///    zero-phase moving average scaled by the forgetting factor α ≤ 1.
///
///  - a speed factor per position-controlled state (speed adaptation): s multiplies the
///    state's position gains (of the outputs that move: not `hold`), orientation gains,
///    commanded velocities and search-pattern speed, and divides its time_in_state
///    thresholds. After a successful repetition that stayed within the force margin in
///    that state (peak |F|, peak |τ|, force- and torque-tracking overshoot, share of samples
///    with a joint at its velocity limit), s grows by speed_growth up to max_speed; a
///    margin violation in the state, or a failed repetition, sets it back to the last
///    factor that was safe and stops its growth. The feed-forward is indexed by phase
///    (the time in the state times s), so a time-scaled state reads the table learned at
///    another speed at the same point of its motion, scaled in rate by s;
///  - a learned dwell for the states whose exit is a pure timer (`time_in_state` alone in
///    a guard, or as one branch of a guard's `any`): the time at which the force-tracking
///    error and the lateral position settled in the successful repetitions, times
///    dwell_margin plus dwell_margin_time, replaces the timer when shorter; a failed
///    repetition sets it back to the last dwell that was safe and stops its shortening.
///
/// Bounds (LearningSettings): the hole correction never exceeds max_hole_correction from
/// the nominal model (a larger estimate is scaled back onto that circle); each feed-forward
/// sample is clamped to ±max_feedforward_rate, and each state's table is scaled so that its
/// running integral (the displacement it alone would command) stays within
/// ±max_feedforward_travel. A failed repetition changes nothing.
///
/// Configuration time only: the memory is built, updated and read into a run's
/// configuration between repetitions. Inside a run, Assembly::step() reads it through
/// feedforward() (no allocation, no throw) and a RepetitionRecorder fills preallocated
/// tables.

#include <quatasc/assembly/assembly.hpp>
#include <quatasc/assembly/run_summary.hpp>
#include <quatasc/assembly/runner.hpp>
#include <quatasc/assembly/task_spec.hpp>

#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace quatasc::assembly {

/// What the learning keeps and how fast it moves. Defaults fit the shipped e-stop tasks.
struct LearningSettings {
  /// γ: the share of the last repetition's force-loop velocity added to the feed-forward,
  /// (0, 1]. 0.25 was tuned on the paper task's drawn poses 1–20 (of 0.25, 0.5, 1: the
  /// shortest repetition 5 and the lowest peak force; docs/learning.md).
  double learning_gain = 0.25;
  /// α: the Q-filter's gain, (0, 1]; below 1 old feed-forward decays (forgetting).
  double forgetting = 0.95;
  /// Half-width of the Q-filter's moving average [samples], ≥ 0 (0: no smoothing).
  int filter_half_width = 10;
  /// Largest correction of o1 in its x-y plane [m], > 0. The shipped task's spiral covers
  /// 6 mm around the contact; a hole farther than that is not one this strategy finds.
  double max_hole_correction = 0.006;
  /// Largest feed-forward rate of one output [m/s or rad/s], > 0.
  double max_feedforward_rate = 0.01;
  /// Largest displacement one state's feed-forward commands on its own (the running
  /// integral of its table) [m or rad], > 0.
  double max_feedforward_travel = 0.005;
  /// The next start is this far above the learned contact height [m], > 0.
  double start_clearance = 0.005;
  /// Learn the hole (o1 correction and start height); false: only the feed-forward.
  bool learn_hole = true;
  /// Learn the feed-forward; false: only the hole.
  bool learn_feedforward = true;
  /// Learn the speed factors of `speed_states` (speed adaptation, see the file comment).
  bool learn_speed = true;
  /// Learn the dwell of `dwell_states` (their pure-timer exits fire sooner).
  bool learn_dwell = true;
  /// The states whose duration their position loops, commanded velocities and timers set:
  /// each has its own speed factor. Names are checked against the task (RepetitionMemory).
  std::vector<std::string> speed_states = {"go_to_start", "search", "reorient", "release"};
  /// The states whose pure-timer exit is learned (not also in speed_states).
  std::vector<std::string> dwell_states = {"centre"};
  /// Growth of a speed factor per safe success, (1, 2].
  double speed_growth = 1.25;
  /// s_max, the largest speed factor, [1, 5]: 3 keeps every position loop within the fast
  /// task's tuned gains (the paper's 2/s start at 6/s, its 0.5/s reorientation at 1.5/s).
  double max_speed = 3.0;
  /// Force margin of a state: the peak |F| in it stays below this [N], > 0.
  double margin_force = 25.0;
  /// The peak |τ| in it stays below this [N m], > 0.
  double margin_torque = 6.0;
  /// The force-tracking overshoot |F| − |F_d| of its force-controlled outputs (the contact
  /// pushing back harder than asked; a force that falls short is not counted) stays below
  /// this [N], > 0.
  double margin_force_error = 10.0;
  /// The same of its torque-controlled outputs, |τ| − |τ_d| [N m], > 0.
  double margin_torque_error = 3.0;
  /// Share of its samples with a joint commanded at ≥ 98 % of its velocity limit, [0, 1].
  double margin_saturated_share = 0.05;
  /// The dwell of a dwell state: settled when every force-controlled output's |F − F_d| and
  /// the lateral force stay within settle_force [N] (> 0) …
  double settle_force = 1.0;
  /// … and the lateral outputs within settle_distance [m] (> 0) of their final values.
  double settle_distance = 0.0002;
  /// The learned dwell: dwell_margin (≥ 1) × the latest settle time + dwell_margin_time [s] (≥ 0).
  double dwell_margin = 1.5;
  double dwell_margin_time = 0.2;
  /// The state whose position reference of `approach_output` is the start height.
  std::string start_state = "go_to_start";
  /// The guarded search for contact: its last value of `approach_output` is the contact height.
  std::string contact_state = "search";
  /// The state whose entry finds the part inserted: the lateral outputs there locate the hole.
  std::string located_state = "release";
  /// The outputs along o1's x and y (the hole's position in the plane of the case).
  std::string lateral_outputs[2] = {"x", "y"};
  /// The output along o1's z (the approach direction).
  std::string approach_output = "z";
};

class RepetitionRecorder;

/// What the repetitions learned (see the file comment). Sized from a task at construction.
class RepetitionMemory {
 public:
  /// Resolves the settings' state and output names against `spec` and sizes the tables (a
  /// state's table spans its timeout). Throws std::invalid_argument naming the setting and
  /// listing the valid values.
  RepetitionMemory(const TaskSpec& spec, const LearningSettings& settings);

  const LearningSettings& settings() const { return settings_; }
  /// Successful repetitions learned from.
  int updates() const { return updates_; }
  /// A hole has been located (after the first success with learn_hole).
  bool has_hole() const { return has_hole_; }
  /// The o1 correction: the located hole in the nominal f1 (= o1) axes, x and y [m].
  const Eigen::Vector2d& hole_offset() const { return hole_offset_; }
  /// The learned start height of the approach output [m] (NaN before a contact was learned).
  double start_height() const { return start_height_; }

  /// `spec` with what was learned applied: o1 moved by hole_offset() in its own x-y plane
  /// and the start state's approach reference lowered to start_height() (never raised).
  TaskSpec corrected(const TaskSpec& spec) const;
  /// The shift of o1 in the world that corrected() applies [m].
  Eigen::Vector3d o1_shift_W(const TaskSpec& spec) const;

  /// The speed factor of `state` the next run uses (1: the task's own speed).
  double speed_factor(int state) const noexcept;
  /// The last speed factor of `state` that was safe (a success within its margin).
  double safe_speed_factor(int state) const noexcept;
  /// The speed factor's growth has stopped (after a margin violation or a failure).
  bool speed_frozen(int state) const noexcept;
  /// The dwell the next run uses for `state`'s pure-timer exit [s] (NaN: the task's own).
  double dwell(int state) const noexcept;
  /// The latest successful repetition's settle time in `state` [s] (NaN: none).
  double settle_time(int state) const noexcept;
  /// Sets the speed factor the next run of `state` uses (tests and tools), [1, max_speed];
  /// throws std::invalid_argument for a state not in speed_states or a factor outside.
  void set_speed_factor(int state, double factor);
  /// The learned table of `output` in `state`, in phase: entry m is the rate at the task's
  /// own time m h of the stay, at speed factor 1 [m/s or rad/s].
  const std::vector<double>& feedforward_table(int state, int output) const;
  /// Index of a state of the task, or −1.
  int state_index(const std::string& name) const;

  /// The feed-forward rate of `output` at sample `k` of a stay in `state` [m/s or rad/s],
  /// read at the phase k · s of the state's speed factor s and scaled by s; 0 outside
  /// the tables. No allocation, no throw.
  double feedforward(int state, int output, int k) const noexcept;
  /// Largest |feed-forward| over every table [m/s or rad/s].
  double max_abs_feedforward() const;

  /// Learns from a finished repetition recorded by `recorder`. A failed repetition
  /// (`success` false) changes nothing and returns false.
  bool learn(const RepetitionRecorder& recorder, bool success);

 private:
  friend class RepetitionRecorder;
  std::vector<double>& table(int state, int output) {
    return tables_[static_cast<std::size_t>(state * outputs_ + output)];
  }

  LearningSettings settings_;
  int states_ = 0;
  int outputs_ = 0;
  double period_ = 0.0;
  int start_state_ = -1, contact_state_ = -1, located_state_ = -1;
  int lateral_[2] = {-1, -1};
  int approach_ = -1;
  std::vector<std::string> state_names_;
  std::vector<int> capacity_;  // per state: samples in its timeout
  // Speed adaptation and dwell, per state.
  std::vector<char> speed_state_, dwell_state_;
  std::vector<double> speed_, safe_speed_;
  std::vector<char> frozen_;
  std::vector<double> dwell_, safe_dwell_, settle_;
  std::vector<char> dwell_frozen_;
  void apply_speed_and_dwell(TaskSpec& spec) const;
  void learn_feedforward(const RepetitionRecorder& rec);
  void learn_speed(const RepetitionRecorder& rec, bool success);
  void learn_dwell(const RepetitionRecorder& rec, bool success);
  std::vector<std::vector<double>> tables_;  // states × outputs: u_j(k)
  bool has_hole_ = false;
  Eigen::Vector2d hole_offset_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d hole_sum_ = Eigen::Vector2d::Zero();  // of the successes' estimates
  int hole_count_ = 0;
  double start_height_ = 0.0;
  int updates_ = 0;
};

/// Records a repetition for RepetitionMemory::learn: per state (its first stay) and per
/// output in force or torque mode, the force loop's velocity K (F − F_d) at each sample;
/// the contact height and the located hole. Sized at construction; commanded() neither
/// allocates nor throws.
class RepetitionRecorder final : public StepObserver {
 public:
  /// `velocity_limits` [rad/s] (empty: no saturation check) are the robot's joint limits.
  explicit RepetitionRecorder(const RepetitionMemory& memory, const Eigen::VectorXd& velocity_limits = {});
  void commanded(const Assembly& assembly, const StepRecord& record) noexcept override;

  /// What the run did in `state` (all its stays), for the force margin [N, N m].
  struct StateMargin {
    double peak_force = 0.0, peak_torque = 0.0, force_error = 0.0, torque_error = 0.0;
    int samples = 0, saturated = 0;
  };
  const StateMargin& margin(int state) const { return margin_[static_cast<std::size_t>(state)]; }
  /// The state stayed within the settings' margin in this run (true when never visited).
  bool within_margin(int state) const noexcept;

  /// The located hole's x, y in the run's f1 axes [m] (valid when located()).
  bool located() const { return located_; }
  const Eigen::Vector2d& hole() const { return hole_; }
  /// The approach output when the contact state ended [m] (valid when contacted()).
  bool contacted() const { return contacted_; }
  double contact_height() const { return contact_height_; }

 private:
  friend class RepetitionMemory;
  const RepetitionMemory* memory_;
  std::vector<std::vector<double>> feedback_;  // states × outputs
  std::vector<int> length_;                    // states × outputs: samples recorded (0: not force-controlled)
  std::vector<char> visited_;                  // per state: its first stay has begun
  std::vector<StateMargin> margin_;            // per state
  Eigen::VectorXd velocity_limits_;
  // Dwell states, their first stay: per sample the lateral outputs and the largest force error.
  std::vector<std::vector<double>> settle_x_, settle_y_, settle_error_;
  std::vector<int> settle_length_;
  int current_ = -1;
  int entry_sample_ = 0;
  bool recording_ = false;
  bool located_ = false, contacted_ = false, in_contact_state_ = false;
  Eigen::Vector2d hole_ = Eigen::Vector2d::Zero();
  double contact_height_ = 0.0;
};

/// One repetition of a series.
struct RepetitionResult {
  int repetition = 0;  ///< 1 … N
  RunSummary summary;
  /// What the run started from: the o1 correction [m] and start height [m] (NaN: nominal).
  Eigen::Vector2d hole_offset = Eigen::Vector2d::Zero();
  double start_height = 0.0;
  bool used_learning = false;
  /// The true hole in the nominal f1 axes [m] (the case's drawn or given pose), and the
  /// distance of the hole estimate this repetition ended with from it [m] (NaN before any).
  Eigen::Vector2d true_hole = Eigen::Vector2d::Zero();
  double hole_error = 0.0;
  /// Largest |feed-forward| the run was given [m/s or rad/s].
  double max_feedforward = 0.0;
  /// The speed factor of each of the settings' speed_states and the dwell of each of its
  /// dwell_states [s] (NaN: the task's own) this run used; empty without learning.
  std::vector<std::pair<std::string, double>> speed_factors;
  std::vector<std::pair<std::string, double>> dwells;
  /// The speed states this run left the force margin in (their factors went back).
  std::vector<std::string> margin_violations;
};

/// Runs `repeats` (≥ 1) repetitions of `options`' assembly at one case pose (its draw or
/// given offset), repetition r with its own sensor noise stream (RunOptions::repetition =
/// r − 1). With `learn`, each run starts from what the successful ones before it learned
/// (`settings`); without, the repetitions are the identical baseline. Throws
/// std::invalid_argument for repeats < 1 or bad settings; configuration errors as
/// run_assembly. options.out_dir is ignored (the caller writes the series' table).
std::vector<RepetitionResult> run_repetitions(const RunOptions& options, int repeats, bool learn,
                                              const LearningSettings& settings = {});

/// The sensor noise seed of repetition `repetition` (0: `noise_seed` itself, the plain
/// run's; r > 0: a stream mixed from it and r, so a series is reproducible for a seed).
std::uint64_t repetition_noise_seed(std::uint64_t noise_seed, int repetition);

/// Checks the settings' numbers (names are checked against a task by RepetitionMemory).
/// Throws std::invalid_argument naming the field and its range.
void validate(const LearningSettings& settings);

}  // namespace quatasc::assembly
