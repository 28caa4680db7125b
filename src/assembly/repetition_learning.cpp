#include <quatasc/assembly/repetition_learning.hpp>

#include "phase_table.hpp"

#include <quatasc/sim/scene_config.hpp>
#include <quatasc/sim/uncertainty.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

namespace quatasc::assembly {

namespace {

void require(bool ok, const std::string& field, const std::string& range) {
  if (!ok) throw std::invalid_argument("learning setting " + field + ": expected " + range);
}

std::string list(const std::vector<std::string>& names) {
  std::string out = "[";
  for (std::size_t i = 0; i < names.size(); ++i) out += (i ? ", " : "") + names[i];
  return out + "]";
}

int find_state(const TaskSpec& spec, const std::string& name, const char* field) {
  std::vector<std::string> names;
  for (std::size_t i = 0; i < spec.states.size(); ++i) {
    if (spec.states[i].name == name) return static_cast<int>(i);
    names.push_back(spec.states[i].name);
  }
  throw std::invalid_argument(std::string("learning setting ") + field + ": task '" + spec.name + "' has no state '" +
                              name + "'; its states are " + list(names));
}

int find_output(const TaskSpec& spec, const std::string& name, const char* field) {
  std::vector<std::string> names;
  for (std::size_t i = 0; i < spec.outputs.size(); ++i) {
    if (spec.outputs[i].name == name) {
      if (spec.outputs[i].kind == task::OutputKind::kAngularVelocity)
        throw std::invalid_argument(std::string("learning setting ") + field + ": output '" + name +
                                    "' is an angular velocity; a translation output is needed");
      return static_cast<int>(i);
    }
    names.push_back(spec.outputs[i].name);
  }
  throw std::invalid_argument(std::string("learning setting ") + field + ": task '" + spec.name + "' has no output '" +
                              name + "'; its outputs are " + list(names));
}

bool force_like(task::ControlMode m) { return m == task::ControlMode::kForce || m == task::ControlMode::kTorque; }

// A new noise stream per repetition: splitmix64 of the draw's stream and the repetition.
std::uint64_t mix(std::uint64_t seed, std::uint64_t repetition) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ull * (repetition + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

}  // namespace

void validate(const LearningSettings& s) {
  require(s.learning_gain > 0 && s.learning_gain <= 1, "learning_gain", "a value in (0, 1]");
  require(s.forgetting > 0 && s.forgetting <= 1, "forgetting", "a value in (0, 1]");
  require(s.filter_half_width >= 0 && s.filter_half_width <= 1000, "filter_half_width", "0 ... 1000 samples");
  require(s.max_hole_correction > 0 && std::isfinite(s.max_hole_correction), "max_hole_correction",
          "a finite distance > 0 [m]");
  require(s.max_feedforward_rate > 0 && std::isfinite(s.max_feedforward_rate), "max_feedforward_rate",
          "a finite rate > 0 [m/s or rad/s]");
  require(s.max_feedforward_travel > 0 && std::isfinite(s.max_feedforward_travel), "max_feedforward_travel",
          "a finite distance > 0 [m or rad]");
  require(s.start_clearance > 0 && std::isfinite(s.start_clearance), "start_clearance", "a finite distance > 0 [m]");
  require(s.speed_growth > 1 && s.speed_growth <= 2, "speed_growth", "a factor in (1, 2]");
  require(s.max_speed >= 1 && s.max_speed <= 5, "max_speed", "a factor in [1, 5]");
  const auto positive = [](double v) { return v > 0 && std::isfinite(v); };
  require(positive(s.margin_force), "margin_force", "a finite force > 0 [N]");
  require(positive(s.margin_torque), "margin_torque", "a finite torque > 0 [N m]");
  require(positive(s.margin_force_error), "margin_force_error", "a finite force > 0 [N]");
  require(positive(s.margin_torque_error), "margin_torque_error", "a finite torque > 0 [N m]");
  require(s.margin_saturated_share >= 0 && s.margin_saturated_share <= 1, "margin_saturated_share",
          "a share in [0, 1]");
  require(positive(s.settle_force), "settle_force", "a finite force > 0 [N]");
  require(positive(s.settle_distance), "settle_distance", "a finite distance > 0 [m]");
  require(s.dwell_margin >= 1 && std::isfinite(s.dwell_margin), "dwell_margin", "a finite factor >= 1");
  require(s.dwell_margin_time >= 0 && std::isfinite(s.dwell_margin_time), "dwell_margin_time",
          "a finite time >= 0 [s]");
  for (const std::string& d : s.dwell_states)
    require(std::find(s.speed_states.begin(), s.speed_states.end(), d) == s.speed_states.end(), "dwell_states",
            "states not also in speed_states ('" + d + "' is in both: its timers are scaled by its speed)");
}

std::uint64_t repetition_noise_seed(std::uint64_t noise_seed, int repetition) {
  return repetition <= 0 ? noise_seed : mix(noise_seed, static_cast<std::uint64_t>(repetition));
}

RepetitionMemory::RepetitionMemory(const TaskSpec& spec, const LearningSettings& settings) : settings_(settings) {
  validate(settings_);
  states_ = static_cast<int>(spec.states.size()) + 1;  // + the safe stop, which never learns
  outputs_ = static_cast<int>(spec.outputs.size());
  period_ = spec.control.period;
  start_state_ = find_state(spec, settings_.start_state, "start_state");
  contact_state_ = find_state(spec, settings_.contact_state, "contact_state");
  located_state_ = find_state(spec, settings_.located_state, "located_state");
  lateral_[0] = find_output(spec, settings_.lateral_outputs[0], "lateral_outputs[0]");
  lateral_[1] = find_output(spec, settings_.lateral_outputs[1], "lateral_outputs[1]");
  approach_ = find_output(spec, settings_.approach_output, "approach_output");
  capacity_.assign(static_cast<std::size_t>(states_), 0);
  for (std::size_t s = 0; s < spec.states.size(); ++s)
    capacity_[s] = static_cast<int>(std::ceil(spec.states[s].timeout / spec.control.period)) + 1;
  for (const StateSpec& st : spec.states) state_names_.push_back(st.name);
  state_names_.push_back(kSafeStopState);
  const std::size_t ns = static_cast<std::size_t>(states_);
  speed_state_.assign(ns, 0);
  dwell_state_.assign(ns, 0);
  for (const std::string& n : settings_.speed_states)
    speed_state_[static_cast<std::size_t>(find_state(spec, n, "speed_states"))] = 1;
  for (const std::string& n : settings_.dwell_states)
    dwell_state_[static_cast<std::size_t>(find_state(spec, n, "dwell_states"))] = 1;
  speed_.assign(ns, 1.0);
  safe_speed_.assign(ns, 1.0);
  frozen_.assign(ns, 0);
  dwell_.assign(ns, std::nan(""));
  safe_dwell_.assign(ns, std::nan(""));
  settle_.assign(ns, std::nan(""));
  dwell_frozen_.assign(ns, 0);
  tables_.resize(static_cast<std::size_t>(states_ * outputs_));
  for (int s = 0; s < states_; ++s)
    for (int i = 0; i < outputs_; ++i) table(s, i).assign(static_cast<std::size_t>(capacity_[s]), 0.0);
  start_height_ = std::nan("");
}

Eigen::Vector3d RepetitionMemory::o1_shift_W(const TaskSpec& spec) const {
  if (!has_hole_) return Eigen::Vector3d::Zero();
  return spec.X_W_o1.isometry().linear() * Eigen::Vector3d(hole_offset_.x(), hole_offset_.y(), 0.0);
}

TaskSpec RepetitionMemory::corrected(const TaskSpec& spec) const {
  TaskSpec out = spec;
  out.X_W_o1.position += o1_shift_W(spec);
  if (std::isfinite(start_height_)) {
    StateSpec& start = out.states[static_cast<std::size_t>(start_state_)];
    for (OutputModeSpec& o : start.outputs)
      if (o.output == spec.outputs[static_cast<std::size_t>(approach_)].name &&
          o.mode == task::ControlMode::kPosition && !o.hold)
        o.reference = std::min(o.reference, start_height_);
  }
  apply_speed_and_dwell(out);
  return out;
}

int RepetitionMemory::state_index(const std::string& name) const {
  for (std::size_t i = 0; i < state_names_.size(); ++i)
    if (state_names_[i] == name) return static_cast<int>(i);
  return -1;
}

double RepetitionMemory::feedforward(int state, int output, int k) const noexcept {
  if (state < 0 || state >= states_ || output < 0 || output >= outputs_ || k < 0) return 0.0;
  const std::vector<double>& u = tables_[static_cast<std::size_t>(state * outputs_ + output)];
  const double s = speed_[static_cast<std::size_t>(state)];
  if (s == 1.0) return k < static_cast<int>(u.size()) ? u[static_cast<std::size_t>(k)] : 0.0;
  // The table is in phase (the task's own time): the run at s is at phase k s, and the
  // same displacement in 1/s of the time needs s times the rate.
  const double v = s * phase_lerp(u, static_cast<double>(k) * s);
  return std::clamp(v, -settings_.max_feedforward_rate * s, settings_.max_feedforward_rate * s);
}

double RepetitionMemory::max_abs_feedforward() const {
  double m = 0.0;
  for (const auto& u : tables_)
    for (const double v : u) m = std::max(m, std::abs(v));
  return m;
}

bool RepetitionMemory::learn(const RepetitionRecorder& rec, bool success) {
  if (!success) {
    // Nothing is learned; what was being tried (a faster state, a shorter dwell) goes
    // back to what last succeeded and stops moving.
    if (settings_.learn_speed) learn_speed(rec, false);
    if (settings_.learn_dwell) learn_dwell(rec, false);
    return false;
  }
  if (settings_.learn_hole) {
    if (rec.located()) {
      // The run's f1 was already corrected by hole_offset_: this run's estimate in the
      // nominal axes adds its own reading to it. The hole is the mean of every success's
      // estimate (the tip's play in the hole and the sensor noise average out).
      hole_sum_ += hole_offset_ + rec.hole();
      ++hole_count_;
      Eigen::Vector2d estimate = hole_sum_ / hole_count_;
      const double r = estimate.norm();
      if (r > settings_.max_hole_correction) estimate *= settings_.max_hole_correction / r;
      hole_offset_ = estimate;
      has_hole_ = true;
    }
    // The latest contact: the start follows the hole as it is found (corrected() never
    // raises the start above the task's own).
    if (rec.contacted()) start_height_ = rec.contact_height() + settings_.start_clearance;
  }
  if (settings_.learn_feedforward) learn_feedforward(rec);
  if (settings_.learn_dwell) learn_dwell(rec, true);
  if (settings_.learn_speed) learn_speed(rec, true);
  ++updates_;
  return true;
}

void RepetitionMemory::learn_feedforward(const RepetitionRecorder& rec) {
  const int w = settings_.filter_half_width;
  std::vector<double> raw, phase;
  for (int s = 0; s < states_; ++s)
    for (int i = 0; i < outputs_; ++i) {
      const std::size_t slot = static_cast<std::size_t>(s * outputs_ + i);
      const int n_run = rec.length_[slot];
      std::vector<double>& u = table(s, i);
      if (n_run == 0) continue;  // not force-controlled in this run's stay: keep what was learned
      // The run's samples onto the table's phase grid: sample k of a run at speed factor
      // v is at phase k v, and its rate is v times the phase rate.
      const double v = speed_[static_cast<std::size_t>(s)];
      const std::vector<double>& e_run = rec.feedback_[slot];
      int n = n_run;
      phase.assign(u.size(), 0.0);
      if (v == 1.0) {
        for (int k = 0; k < n; ++k) phase[static_cast<std::size_t>(k)] = e_run[static_cast<std::size_t>(k)];
      } else {
        n = std::min(static_cast<int>(u.size()), static_cast<int>(std::floor((n_run - 1) * v)) + 1);
        const std::vector<double> stay(e_run.begin(), e_run.begin() + n_run);
        for (int m = 0; m < n; ++m) phase[static_cast<std::size_t>(m)] = phase_lerp(stay, m / v) / v;
      }
      // u + γ e over the samples of this stay; beyond them nothing was measured: 0.
      raw.assign(u.size(), 0.0);
      for (int k = 0; k < n; ++k)
        raw[static_cast<std::size_t>(k)] =
            u[static_cast<std::size_t>(k)] + settings_.learning_gain * phase[static_cast<std::size_t>(k)];
      // Q: zero-phase moving average over the stay (shorter windows at its ends), times α.
      for (int k = 0; k < static_cast<int>(u.size()); ++k) {
        if (k >= n) {
          u[static_cast<std::size_t>(k)] = 0.0;
          continue;
        }
        const int a = std::max(0, k - w), b = std::min(n - 1, k + w);
        double sum = 0.0;
        for (int j = a; j <= b; ++j) sum += raw[static_cast<std::size_t>(j)];
        const double q = settings_.forgetting * sum / (b - a + 1);
        u[static_cast<std::size_t>(k)] = std::clamp(q, -settings_.max_feedforward_rate, settings_.max_feedforward_rate);
      }
      // The travel bound: the table's running integral alone stays within ±max travel.
      double travel = 0.0, worst = 0.0;
      for (int k = 0; k < n; ++k) {
        travel += u[static_cast<std::size_t>(k)] * period_;
        worst = std::max(worst, std::abs(travel));
      }
      if (worst > settings_.max_feedforward_travel)
        for (double& x : u) x *= settings_.max_feedforward_travel / worst;
    }
}

RepetitionRecorder::RepetitionRecorder(const RepetitionMemory& memory, const Eigen::VectorXd& velocity_limits)
    : memory_(&memory), velocity_limits_(velocity_limits) {
  const std::size_t slots = static_cast<std::size_t>(memory.states_ * memory.outputs_);
  feedback_.resize(slots);
  length_.assign(slots, 0);
  for (int s = 0; s < memory.states_; ++s)
    for (int i = 0; i < memory.outputs_; ++i)
      feedback_[static_cast<std::size_t>(s * memory.outputs_ + i)].assign(
          static_cast<std::size_t>(memory.capacity_[static_cast<std::size_t>(s)]), 0.0);
  visited_.assign(static_cast<std::size_t>(memory.states_), 0);
  const std::size_t ns = static_cast<std::size_t>(memory.states_);
  margin_.assign(ns, StateMargin{});
  settle_x_.resize(ns);
  settle_y_.resize(ns);
  settle_error_.resize(ns);
  settle_length_.assign(ns, 0);
  for (std::size_t s = 0; s < ns; ++s)
    if (memory.dwell_state_[s]) {
      settle_x_[s].assign(static_cast<std::size_t>(memory.capacity_[s]), 0.0);
      settle_y_[s].assign(static_cast<std::size_t>(memory.capacity_[s]), 0.0);
      settle_error_[s].assign(static_cast<std::size_t>(memory.capacity_[s]), 0.0);
    }
}

bool RepetitionRecorder::within_margin(int state) const noexcept {
  if (state < 0 || state >= memory_->states_) return true;
  const StateMargin& m = margin_[static_cast<std::size_t>(state)];
  const LearningSettings& s = memory_->settings_;
  return m.peak_force < s.margin_force && m.peak_torque < s.margin_torque && m.force_error < s.margin_force_error &&
         m.torque_error < s.margin_torque_error && m.saturated <= s.margin_saturated_share * m.samples;
}

void RepetitionRecorder::commanded(const Assembly& assembly, const StepRecord& r) noexcept {
  const RepetitionMemory& m = *memory_;
  const task::TaskData& data = assembly.task_data();
  if (r.entered) {
    if (current_ == m.contact_state_) {  // leaving the search: the contact height is its last sample's
      contacted_ = true;
    }
    current_ = r.state;
    entry_sample_ = r.sample;
    recording_ = r.state >= 0 && r.state < m.states_ && !visited_[static_cast<std::size_t>(r.state)];
    if (recording_) visited_[static_cast<std::size_t>(r.state)] = 1;
    if (r.state == m.located_state_ && !located_) {
      located_ = true;
      hole_ = Eigen::Vector2d(data.y[m.lateral_[0]], data.y[m.lateral_[1]]);
    }
  }
  if (r.state == m.contact_state_ && !contacted_) contact_height_ = data.y[m.approach_];
  if (r.state < 0 || r.state >= m.states_) return;
  const std::size_t st = static_cast<std::size_t>(r.state);
  // The force margin of the state, over all its samples: the contact wrench, the force
  // loops' tracking errors (the law's K (F − F_d) over K) and the joints at their limit.
  StateMargin& mg = margin_[st];
  ++mg.samples;
  if (r.guards) {
    mg.peak_force = std::max(mg.peak_force, r.guards->force.norm());
    mg.peak_torque = std::max(mg.peak_torque, r.guards->torque.norm());
  }
  double force_error = 0.0;
  for (int i = 0; i < m.outputs_; ++i) {
    const task::OutputCommand& c = data.commands[static_cast<std::size_t>(i)];
    if (!force_like(c.mode) || !(c.force_gain > 0)) continue;
    // The overshoot |F| − |F_d| (F − F_d is the law's K (F − F_d) over K): the contact
    // pushing back harder than asked. A force that falls short (the part dropping in
    // while it straightens) is the force loop's to recover, no danger, and not counted.
    const double f = c.force + (data.ydot_d[i] - c.velocity) / c.force_gain;
    const double err = std::max(0.0, std::abs(f) - std::abs(c.force));
    if (c.mode == task::ControlMode::kForce) {
      mg.force_error = std::max(mg.force_error, err);
      force_error = std::max(force_error, std::abs(f - c.force));  // settled: either way
    } else {
      mg.torque_error = std::max(mg.torque_error, err);
    }
  }
  if (r.qdot_command && velocity_limits_.size() == r.qdot_command->size()) {
    bool saturated = false;
    for (Eigen::Index j = 0; j < velocity_limits_.size(); ++j)
      saturated = saturated || std::abs((*r.qdot_command)[j]) >= 0.98 * velocity_limits_[j];
    mg.saturated += saturated ? 1 : 0;
  }
  if (!recording_) return;
  const int k = r.sample - entry_sample_;
  if (m.dwell_state_[st] && k < static_cast<int>(settle_x_[st].size())) {
    const double lateral = r.guards ? std::hypot(r.guards->force.x(), r.guards->force.y()) : 0.0;
    settle_x_[st][static_cast<std::size_t>(k)] = data.y[m.lateral_[0]];
    settle_y_[st][static_cast<std::size_t>(k)] = data.y[m.lateral_[1]];
    settle_error_[st][static_cast<std::size_t>(k)] = std::max(force_error, lateral);
    settle_length_[st] = k + 1;
  }
  for (int i = 0; i < m.outputs_; ++i) {
    const task::OutputCommand& c = data.commands[static_cast<std::size_t>(i)];
    if (!force_like(c.mode)) continue;
    const std::size_t slot = static_cast<std::size_t>(r.state * m.outputs_ + i);
    std::vector<double>& e = feedback_[slot];
    if (k >= static_cast<int>(e.size())) continue;
    e[static_cast<std::size_t>(k)] = data.ydot_d[i] - c.velocity;  // the force loop's part, K (F − F_d)
    length_[slot] = k + 1;
  }
}

std::vector<RepetitionResult> run_repetitions(const RunOptions& options, int repeats, bool learn,
                                              const LearningSettings& settings) {
  if (repeats < 1) throw std::invalid_argument("repeat: expected N >= 1 repetitions, got " + std::to_string(repeats));
  validate(settings);
  RunOptions o = options;
  o.out_dir.clear();
  std::unique_ptr<RepetitionMemory> memory;
  std::vector<RepetitionResult> results;
  for (int r = 0; r < repeats; ++r) {
    RunOptions run = o;
    run.repetition = r;
    run.learned = learn && memory && memory->updates() > 0 ? memory.get() : nullptr;
    RepetitionResult result;
    result.repetition = r + 1;
    result.used_learning = run.learned != nullptr;
    result.start_height = run.learned ? run.learned->start_height() : std::nan("");
    result.hole_offset = run.learned ? run.learned->hole_offset() : Eigen::Vector2d::Zero();
    result.max_feedforward = run.learned ? run.learned->max_abs_feedforward() : 0.0;
    if (learn) {
      for (const std::string& n : settings.speed_states)
        result.speed_factors.emplace_back(n, memory ? memory->speed_factor(memory->state_index(n)) : 1.0);
      for (const std::string& n : settings.dwell_states)
        result.dwells.emplace_back(n, memory ? memory->dwell(memory->state_index(n)) : std::nan(""));
    }
    {
      Assembly assembly(run);
      // Sized from the task as given (the first run learned nothing); the baseline needs none.
      if (learn && !memory) memory = std::make_unique<RepetitionMemory>(assembly.spec(), settings);
      SummaryMetrics metrics(assembly);
      assembly.add_observer(metrics);
      std::unique_ptr<RepetitionRecorder> recorder;
      if (learn) {
        recorder = std::make_unique<RepetitionRecorder>(*memory, assembly.model().velocity_limits());
        assembly.add_observer(*recorder);
      }
      while (assembly.step() == StepOutcome::kRunning) {}
      result.summary = assembly.finish();
      result.true_hole = assembly.true_hole_in_f1();
      if (learn) {
        if (result.summary.success && settings.learn_speed)
          for (const std::string& n : settings.speed_states)
            if (!recorder->within_margin(memory->state_index(n))) result.margin_violations.push_back(n);
        memory->learn(*recorder, result.summary.success);
      }
    }
    result.hole_error = learn && memory->has_hole() ? (memory->hole_offset() - result.true_hole).norm() : std::nan("");
    results.push_back(std::move(result));
  }
  return results;
}

}  // namespace quatasc::assembly
