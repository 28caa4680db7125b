#include <quatasc/assembly/run_summary.hpp>

#include <quatasc/geometry/conventions.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace quatasc::assembly {

TimingStats timing_stats(std::vector<double>& values) {
  TimingStats s;
  if (values.empty()) return s;
  std::sort(values.begin(), values.end());
  const auto at = [&](double fraction) {
    // Nearest-rank percentile: the smallest value with at least `fraction` of the sample at or below it.
    const auto rank = static_cast<std::size_t>(std::ceil(fraction * static_cast<double>(values.size())));
    return values[std::min(values.size() - 1, rank == 0 ? 0 : rank - 1)];
  };
  s.median = at(0.5);
  s.p99 = at(0.99);
  s.max = values.back();
  return s;
}

Eigen::Index wrist_begin(Eigen::Index num_joints) { return num_joints > 3 ? num_joints - 3 : num_joints; }

void MetricsAccumulator::configure(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                                   const Eigen::VectorXd& velocity_limits, int max_samples) {
  lower_ = lower;
  upper_ = upper;
  vmax_ = velocity_limits;
  q_prev_.setZero(lower.size());
  qdot_prev_.setZero(lower.size());
  motion_.setZero(lower.size());
  first_wrist_joint_ = wrist_begin(lower.size());
  step_us_.clear();
  solve_us_.clear();
  step_us_.reserve(static_cast<std::size_t>(max_samples));
  solve_us_.reserve(static_cast<std::size_t>(max_samples));
  have_prev_ = false;
  partial_ = RunSummary{};
  set_window(-1, -1);
}

void MetricsAccumulator::set_window(int begin_state, int end_state) {
  window_begin_ = begin_state;
  window_end_ = end_state;
  window_phase_ = WindowPhase::kBefore;
  previous_in_window_ = false;
  window_base_ = window_wrist_ = window_kinetic_ = 0.0;
}

void MetricsAccumulator::add_sample(double h, int state, const Eigen::VectorXd& q, const Eigen::VectorXd& qdot,
                                    double kinetic_energy, double contact_force, double redundant_omega,
                                    double step_time_us, double solve_time_us, qp::Status status) {
  RunSummary& s = partial_;
  ++s.samples;
  if (window_begin_ >= 0 && window_end_ >= 0) {
    if (window_phase_ == WindowPhase::kBefore && state == window_begin_) window_phase_ = WindowPhase::kInside;
    if (window_phase_ == WindowPhase::kInside && state == window_end_) window_phase_ = WindowPhase::kAfter;
  }
  const bool in_window = window_phase_ == WindowPhase::kInside;
  if (in_window) window_kinetic_ += kinetic_energy * h;
  for (Eigen::Index i = 0; i < q.size(); ++i) {
    // A small tolerance absorbs the rounding of the servo's clamping.
    if (q[i] < lower_[i] - 1e-9 || q[i] > upper_[i] + 1e-9) s.joint_limits_respected = false;
    if (lower_[i] > -kNoLimit && upper_[i] < kNoLimit)
      s.min_joint_limit_distance_rad = std::min({s.min_joint_limit_distance_rad, q[i] - lower_[i], upper_[i] - q[i]});
    const double ratio = std::abs(qdot[i]) / vmax_[i];
    if (ratio > 1.0 + 1e-9) s.velocity_limits_respected = false;
    s.max_qdot_ratio = std::max(s.max_qdot_ratio, ratio);
    if (have_prev_) {
      const double step = std::abs(q[i] - q_prev_[i]);
      motion_[i] += step;
      if (previous_in_window_) (i < first_wrist_joint_ ? window_base_ : window_wrist_) += step;
      s.max_qdot_jump = std::max(s.max_qdot_jump, std::abs(qdot[i] - qdot_prev_[i]));
    }
  }
  q_prev_ = q;
  qdot_prev_ = qdot;
  have_prev_ = true;
  previous_in_window_ = in_window;
  s.kinetic_energy_J += kinetic_energy * h;
  s.redundant_rotation_rad += std::abs(redundant_omega) * h;
  s.peak_force_N = std::max(s.peak_force_N, contact_force);
  // Capacity was reserved in configure(); beyond it samples are not timed rather than reallocating.
  if (step_us_.size() < step_us_.capacity()) step_us_.push_back(step_time_us);
  if (solve_us_.size() < solve_us_.capacity()) solve_us_.push_back(solve_time_us);
  ++s.qp_status_counts[static_cast<std::size_t>(status)];
  if (status != qp::Status::kSolved) ++s.qp_not_solved;
}

void MetricsAccumulator::add_manipulability(double manipulability) {
  double& m = partial_.min_manipulability;
  if (std::isfinite(manipulability) && !(m <= manipulability)) m = manipulability;  // NaN: the first
}

void MetricsAccumulator::add_final_state(const Eigen::VectorXd& q) {
  if (!have_prev_ || q.size() != q_prev_.size() || !q.allFinite()) return;
  for (Eigen::Index i = 0; i < q.size(); ++i) {
    const double step = std::abs(q[i] - q_prev_[i]);
    motion_[i] += step;
    if (previous_in_window_) (i < first_wrist_joint_ ? window_base_ : window_wrist_) += step;
  }
  have_prev_ = false;
}

void MetricsAccumulator::finish(RunSummary& out) {
  const RunSummary& s = partial_;
  out.samples = s.samples;
  out.peak_force_N = s.peak_force_N;
  out.max_qdot_ratio = s.max_qdot_ratio;
  out.max_qdot_jump = s.max_qdot_jump;
  out.min_joint_limit_distance_rad = s.min_joint_limit_distance_rad;
  out.min_manipulability = s.min_manipulability;
  out.kinetic_energy_J = s.kinetic_energy_J;
  out.redundant_rotation_rad = s.redundant_rotation_rad;
  out.joint_limits_respected = s.joint_limits_respected;
  out.velocity_limits_respected = s.velocity_limits_respected;
  out.qp_status_counts = s.qp_status_counts;
  out.qp_not_solved = s.qp_not_solved;
  out.motion_joint.assign(motion_.data(), motion_.data() + motion_.size());
  out.motion_base_rad = out.motion_wrist_rad = 0.0;
  for (Eigen::Index i = 0; i < motion_.size(); ++i)
    (i < first_wrist_joint_ ? out.motion_base_rad : out.motion_wrist_rad) += motion_[i];
  const bool window_closed = window_phase_ == WindowPhase::kAfter;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  out.window_motion_base_rad = window_closed ? window_base_ : nan;
  out.window_motion_wrist_rad = window_closed ? window_wrist_ : nan;
  out.window_kinetic_energy_J = window_closed ? window_kinetic_ : nan;
  out.step_time_us = timing_stats(step_us_);
  out.solve_time_us = timing_stats(solve_us_);
}

std::string json_quote(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          out += buf;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

namespace {
// JSON has no NaN or infinity: such a value is written as null.
std::string number(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}
std::string timing(const TimingStats& t) {
  return "{\"median\": " + number(t.median) + ", \"p99\": " + number(t.p99) + ", \"max\": " + number(t.max) + "}";
}
}  // namespace

std::string to_json(const RunSummary& s) {
  std::ostringstream o;
  o << "{\n";
  o << "  \"task\": " << json_quote(s.task) << ",\n";
  o << "  \"solver\": " << json_quote(s.solver) << ",\n";
  o << "  \"weighting\": " << json_quote(s.weighting) << ",\n";
  o << "  \"representation\": " << json_quote(s.representation) << ",\n";
  o << "  \"seed\": " << s.seed << ",\n";
  o << "  \"uncertainty_scale\": " << number(s.uncertainty_scale) << ",\n";
  const RunSummary::Truth& t = s.truth;
  o << "  \"truth\": {\"case_dx_mm\": " << number(t.case_dx_mm) << ", \"case_dy_mm\": " << number(t.case_dy_mm)
    << ", \"case_dyaw_deg\": " << number(t.case_dyaw_deg) << ", \"case_roll_deg\": " << number(t.case_roll_deg)
    << ", \"case_pitch_deg\": " << number(t.case_pitch_deg) << ", \"grasp_dx_mm\": " << number(t.grasp_dx_mm)
    << ", \"grasp_dy_mm\": " << number(t.grasp_dy_mm) << ", \"grasp_dyaw_deg\": " << number(t.grasp_dyaw_deg)
    << ", \"sensor_bias_N_Nm\": [";
  for (std::size_t i = 0; i < t.sensor_bias.size(); ++i) o << (i ? ", " : "") << number(t.sensor_bias[i]);
  o << "]},\n";
  o << "  \"success\": " << (s.success ? "true" : "false") << ",\n";
  o << "  \"reason\": " << json_quote(s.reason) << ",\n";
  o << "  \"states\": [";
  for (std::size_t i = 0; i < s.states.size(); ++i) o << (i ? ", " : "") << json_quote(s.states[i]);
  o << "],\n  \"time_in_state_s\": [";
  for (std::size_t i = 0; i < s.time_in_state_s.size(); ++i)
    o << (i ? ", " : "") << "{\"state\": " << json_quote(s.states[i]) << ", \"s\": " << number(s.time_in_state_s[i])
      << "}";
  o << "],\n";
  o << "  \"cycle_time_s\": " << number(s.cycle_time_s) << ",\n";
  o << "  \"peak_force_N\": " << number(s.peak_force_N) << ",\n";
  o << "  \"insertion_depth_mm\": " << number(s.insertion_depth_mm) << ",\n";
  o << "  \"full_depth_mm\": " << number(s.full_depth_mm) << ",\n";
  o << "  \"final_tilt_deg\": " << number(s.final_tilt_deg) << ",\n";
  o << "  \"max_qdot_ratio\": " << number(s.max_qdot_ratio) << ",\n";
  o << "  \"max_qdot_jump\": " << number(s.max_qdot_jump) << ",\n";
  o << "  \"min_joint_limit_distance_rad\": " << number(s.min_joint_limit_distance_rad) << ",\n";
  o << "  \"min_manipulability\": " << number(s.min_manipulability) << ",\n";
  o << "  \"motion_joint_rad\": [";
  for (std::size_t i = 0; i < s.motion_joint.size(); ++i) o << (i ? ", " : "") << number(s.motion_joint[i]);
  o << "],\n";
  o << "  \"motion_base_rad\": " << number(s.motion_base_rad) << ",\n";
  o << "  \"motion_wrist_rad\": " << number(s.motion_wrist_rad) << ",\n";
  o << "  \"kinetic_energy_J\": " << number(s.kinetic_energy_J) << ",\n";
  o << "  \"redundant_rotation_rad\": " << number(s.redundant_rotation_rad) << ",\n";
  o << "  \"window_motion_base_rad\": " << number(s.window_motion_base_rad) << ",\n";
  o << "  \"window_motion_wrist_rad\": " << number(s.window_motion_wrist_rad) << ",\n";
  o << "  \"window_kinetic_energy_J\": " << number(s.window_kinetic_energy_J) << ",\n";
  o << "  \"joint_limits_respected\": " << (s.joint_limits_respected ? "true" : "false") << ",\n";
  o << "  \"velocity_limits_respected\": " << (s.velocity_limits_respected ? "true" : "false") << ",\n";
  o << "  \"step_time_us\": " << timing(s.step_time_us) << ",\n";
  o << "  \"solve_time_us\": " << timing(s.solve_time_us) << ",\n";
  o << "  \"qp_status_counts\": {";
  for (std::size_t i = 0; i < s.qp_status_counts.size(); ++i)
    o << (i ? ", " : "") << json_quote(qp::to_string(static_cast<qp::Status>(i))) << ": " << s.qp_status_counts[i];
  o << "},\n";
  o << "  \"qp_not_solved\": " << s.qp_not_solved << ",\n";
  o << "  \"samples\": " << s.samples << ",\n";
  o << "  \"fault\": " << json_quote(s.fault) << ",\n";
  o << "  \"fault_time_s\": " << number(s.fault_time_s) << ",\n";
  o << "  \"fault_sample\": " << s.fault_sample << ",\n";
  o << "  \"stopped_at_max_time\": " << (s.stopped_at_max_time ? "true" : "false") << ",\n";
  o << "  \"injected_sensor_samples\": " << s.injected_sensor_samples << ",\n";
  o << "  \"injected_solver_samples\": " << s.injected_solver_samples << (s.link.present ? ",\n" : "\n");
  if (s.link.present) {
    const RunSummary::Link& l = s.link;
    o << "  \"link\": {\"received\": " << l.received << ", \"skipped\": " << l.skipped << ", \"lost\": " << l.lost
      << ", \"late\": " << l.late << ", \"out_of_order\": " << l.out_of_order << ", \"rejected\": " << l.rejected
      << ", \"answers\": " << l.answers << ", \"holds\": " << l.holds << ", \"deadline_misses\": " << l.deadline_misses
      << ", \"loop_latency_ms\": {\"median\": " << number(l.loop_latency_median_ms)
      << ", \"p99\": " << number(l.loop_latency_p99_ms) << ", \"worst\": " << number(l.loop_latency_worst_ms)
      << "}, \"sensor\": {\"received\": " << l.sensor_received << ", \"lost\": " << l.sensor_lost
      << ", \"rejected\": " << l.sensor_rejected << "}}\n";
  }
  o << "}\n";
  return o.str();
}

void write_summary_json(const RunSummary& summary, const std::string& path) {
  std::ofstream f(path);
  if (!f) throw std::runtime_error(path + ": cannot open for writing");
  f << to_json(summary);
  if (!f) throw std::runtime_error(path + ": write failed");
}

}  // namespace quatasc::assembly
