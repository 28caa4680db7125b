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

  /// The feed-forward rate of `output` at sample `k` of a stay in `state` [m/s or rad/s];
  /// 0 outside the tables. No allocation, no throw.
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
  std::vector<int> capacity_;                // per state: samples in its timeout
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
  explicit RepetitionRecorder(const RepetitionMemory& memory);
  void commanded(const Assembly& assembly, const StepRecord& record) noexcept override;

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
