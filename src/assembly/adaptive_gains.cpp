// quatasc/assembly/adaptive_gains.hpp: the per-state table of adaptive settings, built
// once, and the per-sample update of the estimators.

#include <quatasc/assembly/adaptive_gains.hpp>

#include <cmath>

namespace quatasc::assembly {

AdaptiveGains::AdaptiveGains(const TaskSpec& spec, int dof)
    : outputs_(static_cast<int>(spec.outputs.size())),
      has_settings_((spec.states.size() + 1) * spec.outputs.size(), 0),
      settings_((spec.states.size() + 1) * spec.outputs.size()),
      estimators_(spec.outputs.size()),
      active_(spec.outputs.size(), 0),
      displacement_(spec.outputs.size(), 0.0),
      fixed_gain_(spec.outputs.size(), 0.0),
      q_previous_(Eigen::VectorXd::Zero(dof)),
      dq_(Eigen::VectorXd::Zero(dof)),
      ds_(Eigen::VectorXd::Zero(static_cast<Eigen::Index>(spec.outputs.size()))) {
  const std::size_t n = spec.outputs.size();
  for (std::size_t i = 0; i < spec.states.size(); ++i) {
    for (const OutputModeSpec& m : spec.states[i].outputs) {
      if (m.mode != task::ControlMode::kForce && m.mode != task::ControlMode::kTorque) continue;
      const int k = spec.find_output(m.output);
      const OutputSpec& o = spec.outputs[static_cast<std::size_t>(k)];
      const AdaptiveGainSpec* a = m.adaptive ? &*m.adaptive : (o.adaptive && !m.adaptive_off ? &*o.adaptive : nullptr);
      if (!a) continue;
      has_settings_[i * n + static_cast<std::size_t>(k)] = 1;
      settings_[i * n + static_cast<std::size_t>(k)] = a->settings;
      any_ = true;
    }
  }
}

void AdaptiveGains::reset() noexcept {
  for (task::AdaptiveForceGain& e : estimators_) e.reset();
  for (std::size_t i = 0; i < active_.size(); ++i) {
    active_[i] = 0;
    displacement_[i] = 0.0;
    fixed_gain_[i] = 0.0;
  }
  have_previous_ = false;
}

void AdaptiveGains::update(int state, bool entered, bool measured, const Eigen::VectorXd& q,
                           task::TaskData& data) noexcept {
  if (!any_ || data.A.rows() != outputs_ || static_cast<int>(data.commands.size()) != outputs_) return;
  // A state entry is booked whatever the sample measured: which outputs adapt, and the
  // state's fixed gain (apply_commands has just written it) as their fallback.
  if (entered) {
    const int states = static_cast<int>(has_settings_.size()) / (outputs_ > 0 ? outputs_ : 1);
    for (int i = 0; i < outputs_; ++i) {
      const auto k = static_cast<std::size_t>(i);
      const task::OutputCommand& c = data.commands[k];
      const bool force_mode = c.mode == task::ControlMode::kForce || c.mode == task::ControlMode::kTorque;
      const bool in_table = state >= 0 && state < states;
      const std::size_t slot = in_table ? static_cast<std::size_t>(state) * static_cast<std::size_t>(outputs_) + k : 0;
      active_[k] = in_table && force_mode && has_settings_[slot];
      fixed_gain_[k] = c.force_gain;
      if (active_[k]) estimators_[k].set_settings(settings_[slot]);
    }
  }
  if (!measured || q.size() != q_previous_.size() || !q.allFinite() || data.A.cols() != q.size()) return;
  // The displacement along every output: A_i Δq (first order in the sample's motion).
  if (have_previous_) {
    dq_ = q - q_previous_;
    ds_.noalias() = data.A * dq_;
    for (int i = 0; i < outputs_; ++i)
      if (std::isfinite(ds_[i])) displacement_[static_cast<std::size_t>(i)] += ds_[i];
  }
  q_previous_ = q;
  have_previous_ = true;
  for (int i = 0; i < outputs_; ++i) {
    const auto k = static_cast<std::size_t>(i);
    if (!active_[k]) continue;
    const double gain = estimators_[k].update(data.generalized_force[i], displacement_[k], fixed_gain_[k]);
    if (std::isfinite(gain) && gain >= 0.0) data.commands[k].force_gain = gain;
  }
}

}  // namespace quatasc::assembly
