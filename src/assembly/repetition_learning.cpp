#include <quatasc/assembly/repetition_learning.hpp>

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
  return out;
}

double RepetitionMemory::feedforward(int state, int output, int k) const noexcept {
  if (state < 0 || state >= states_ || output < 0 || output >= outputs_ || k < 0) return 0.0;
  const std::vector<double>& u = tables_[static_cast<std::size_t>(state * outputs_ + output)];
  return k < static_cast<int>(u.size()) ? u[static_cast<std::size_t>(k)] : 0.0;
}

double RepetitionMemory::max_abs_feedforward() const {
  double m = 0.0;
  for (const auto& u : tables_)
    for (const double v : u) m = std::max(m, std::abs(v));
  return m;
}

bool RepetitionMemory::learn(const RepetitionRecorder& rec, bool success) {
  if (!success) return false;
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
  if (settings_.learn_feedforward) {
    const int w = settings_.filter_half_width;
    std::vector<double> raw;
    for (int s = 0; s < states_; ++s)
      for (int i = 0; i < outputs_; ++i) {
        const std::size_t slot = static_cast<std::size_t>(s * outputs_ + i);
        const int n = rec.length_[slot];
        std::vector<double>& u = table(s, i);
        if (n == 0) continue;  // not force-controlled in this run's stay: keep what was learned
        // u + γ e over the samples of this stay; beyond them nothing was measured: 0.
        raw.assign(u.size(), 0.0);
        for (int k = 0; k < n; ++k)
          raw[static_cast<std::size_t>(k)] = u[static_cast<std::size_t>(k)] +
                                             settings_.learning_gain * rec.feedback_[slot][static_cast<std::size_t>(k)];
        // Q: zero-phase moving average over the stay (shorter windows at its ends), times α.
        for (int k = 0; k < static_cast<int>(u.size()); ++k) {
          if (k >= n) {
            u[static_cast<std::size_t>(k)] = 0.0;
            continue;
          }
          const int a = std::max(0, k - w), b = std::min(n - 1, k + w);
          double sum = 0.0;
          for (int j = a; j <= b; ++j) sum += raw[static_cast<std::size_t>(j)];
          const double v = settings_.forgetting * sum / (b - a + 1);
          u[static_cast<std::size_t>(k)] =
              std::clamp(v, -settings_.max_feedforward_rate, settings_.max_feedforward_rate);
        }
        // The travel bound: the table's running integral alone stays within ±max travel.
        double travel = 0.0, worst = 0.0;
        for (int k = 0; k < n; ++k) {
          travel += u[static_cast<std::size_t>(k)] * period_;
          worst = std::max(worst, std::abs(travel));
        }
        if (worst > settings_.max_feedforward_travel)
          for (double& v : u) v *= settings_.max_feedforward_travel / worst;
      }
  }
  ++updates_;
  return true;
}

RepetitionRecorder::RepetitionRecorder(const RepetitionMemory& memory) : memory_(&memory) {
  const std::size_t slots = static_cast<std::size_t>(memory.states_ * memory.outputs_);
  feedback_.resize(slots);
  length_.assign(slots, 0);
  for (int s = 0; s < memory.states_; ++s)
    for (int i = 0; i < memory.outputs_; ++i)
      feedback_[static_cast<std::size_t>(s * memory.outputs_ + i)].assign(
          static_cast<std::size_t>(memory.capacity_[static_cast<std::size_t>(s)]), 0.0);
  visited_.assign(static_cast<std::size_t>(memory.states_), 0);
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
  if (!recording_) return;
  const int k = r.sample - entry_sample_;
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
    {
      Assembly assembly(run);
      // Sized from the task as given (the first run learned nothing); the baseline needs none.
      if (learn && !memory) memory = std::make_unique<RepetitionMemory>(assembly.spec(), settings);
      SummaryMetrics metrics(assembly);
      assembly.add_observer(metrics);
      std::unique_ptr<RepetitionRecorder> recorder;
      if (learn) {
        recorder = std::make_unique<RepetitionRecorder>(*memory);
        assembly.add_observer(*recorder);
      }
      while (assembly.step() == StepOutcome::kRunning) {}
      result.summary = assembly.finish();
      result.true_hole = assembly.true_hole_in_f1();
      if (learn) memory->learn(*recorder, result.summary.success);
    }
    result.hole_error = learn && memory->has_hole() ? (memory->hole_offset() - result.true_hole).norm() : std::nan("");
    results.push_back(std::move(result));
  }
  return results;
}

}  // namespace quatasc::assembly
