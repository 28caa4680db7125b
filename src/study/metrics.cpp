#include <quatasc/study/metrics.hpp>

#include <algorithm>
#include <stdexcept>

namespace quatasc::study {

namespace {

using S = assembly::RunSummary;
constexpr MetricKind kReal = MetricKind::kReal;

std::vector<Metric> make_metrics() {
  // clang-format off
  return {
    // name                      kind                  value of a run's summary                                cell title                        dec cell paired
    {"cycle_time_s",             kReal,                [](const S& s) { return s.cycle_time_s; },             "cycle time [s]",                 2,  1,  4},
    {"peak_force_N",             kReal,                [](const S& s) { return s.peak_force_N; },             "peak force [N]",                 1,  2,  6},
    {"motion_joint",             MetricKind::kPerJoint, nullptr,                                              nullptr,                          0,  0,  0},
    {"motion_base_rad",          kReal,                [](const S& s) { return s.motion_base_rad; },          "base motion [rad]",              3,  3,  2},
    {"motion_wrist_rad",         kReal,                [](const S& s) { return s.motion_wrist_rad; },         "wrist motion [rad]",             3,  4,  1},
    {"kinetic_energy_J",         kReal,                [](const S& s) { return s.kinetic_energy_J; },         "∫KE dt [J·s]",                   4,  5,  3},
    {"window_motion_base_rad",   kReal,                [](const S& s) { return s.window_motion_base_rad; },   "window base motion [rad]",       3,  6,  8},
    {"window_motion_wrist_rad",  kReal,                [](const S& s) { return s.window_motion_wrist_rad; },  "window wrist motion [rad]",      3,  7,  7},
    {"window_kinetic_energy_J",  kReal,                [](const S& s) { return s.window_kinetic_energy_J; },  "window ∫KE dt [J·s]",            4,  8,  9},
    {"redundant_rotation_rad",   kReal,                [](const S& s) { return s.redundant_rotation_rad; },   "redundant rot. [rad]",           3,  9,  0},
    {"max_qdot_ratio",           kReal,                [](const S& s) { return s.max_qdot_ratio; },           "max q̇/q̇max",                    3, 10,  0},
    {"max_qdot_jump",            kReal,                [](const S& s) { return s.max_qdot_jump; },            "max Δq̇ [rad/s]",                 4, 11,  5},
    {"insertion_depth_mm",       kReal,                [](const S& s) { return s.insertion_depth_mm; },       "depth [mm]",                     2, 12,  0},
    {"final_tilt_deg",           kReal,                [](const S& s) { return s.final_tilt_deg; },           nullptr,                          0,  0,  0},
    {"joint_limits_respected",   MetricKind::kFlag,    [](const S& s) { return s.joint_limits_respected ? 1.0 : 0.0; }, nullptr,                0,  0,  0},
    {"step_time_us_median",      kReal,                [](const S& s) { return s.step_time_us.median; },      "step [µs] median",               1, 15,  0},
    {"step_time_us_p99",         kReal,                [](const S& s) { return s.step_time_us.p99; },         nullptr,                          0,  0,  0},
    {"step_time_us_max",         kReal,                [](const S& s) { return s.step_time_us.max; },         nullptr,                          0,  0,  0},
    {"solve_time_us_median",     kReal,                [](const S& s) { return s.solve_time_us.median; },     "QP [µs] median",                 2, 16,  0},
    {"solve_time_us_p99",        kReal,                [](const S& s) { return s.solve_time_us.p99; },        "QP [µs] p99",                    2, 17,  0},
    {"solve_time_us_max",        kReal,                [](const S& s) { return s.solve_time_us.max; },        nullptr,                          0,  0,  0},
    {"qp_not_solved",            MetricKind::kCount,   [](const S& s) { return double(s.qp_not_solved); },    nullptr,                          0,  0,  0},
    {"samples",                  MetricKind::kCount,   [](const S& s) { return double(s.samples); },          nullptr,                          0,  0,  0},
    // The draw (the truth the controller did not know), for reading failures.
    {"case_dx_mm",               kReal,                [](const S& s) { return s.truth.case_dx_mm; },         nullptr,                          0,  0,  0},
    {"case_dy_mm",               kReal,                [](const S& s) { return s.truth.case_dy_mm; },         nullptr,                          0,  0,  0},
    {"case_dyaw_deg",            kReal,                [](const S& s) { return s.truth.case_dyaw_deg; },      nullptr,                          0,  0,  0},
    {"case_roll_deg",            kReal,                [](const S& s) { return s.truth.case_roll_deg; },      nullptr,                          0,  0,  0},
    {"case_pitch_deg",           kReal,                [](const S& s) { return s.truth.case_pitch_deg; },     nullptr,                          0,  0,  0},
    {"grasp_dx_mm",              kReal,                [](const S& s) { return s.truth.grasp_dx_mm; },        nullptr,                          0,  0,  0},
    {"grasp_dy_mm",              kReal,                [](const S& s) { return s.truth.grasp_dy_mm; },        nullptr,                          0,  0,  0},
    {"grasp_dyaw_deg",           kReal,                [](const S& s) { return s.truth.grasp_dyaw_deg; },     nullptr,                          0,  0,  0},
    {"bias_fx_N",                kReal,                [](const S& s) { return s.truth.sensor_bias[0]; },     nullptr,                          0,  0,  0},
    {"bias_fy_N",                kReal,                [](const S& s) { return s.truth.sensor_bias[1]; },     nullptr,                          0,  0,  0},
    {"bias_fz_N",                kReal,                [](const S& s) { return s.truth.sensor_bias[2]; },     nullptr,                          0,  0,  0},
    {"bias_tx_Nm",               kReal,                [](const S& s) { return s.truth.sensor_bias[3]; },     nullptr,                          0,  0,  0},
    {"bias_ty_Nm",               kReal,                [](const S& s) { return s.truth.sensor_bias[4]; },     nullptr,                          0,  0,  0},
    {"bias_tz_Nm",               kReal,                [](const S& s) { return s.truth.sensor_bias[5]; },     nullptr,                          0,  0,  0},
    {"min_joint_limit_distance_rad", kReal,            [](const S& s) { return s.min_joint_limit_distance_rad; }, "min dist. to joint limit [rad]", 3, 13, 10},
    {"min_manipulability",       kReal,                [](const S& s) { return s.min_manipulability; },       "min manipulability",             4, 14, 11},
  };
  // clang-format on
}

std::vector<std::size_t> ranked(int Metric::*rank) {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < metrics().size(); ++i)
    if (metrics()[i].*rank > 0) out.push_back(i);
  std::sort(out.begin(), out.end(),
            [rank](std::size_t a, std::size_t b) { return metrics()[a].*rank < metrics()[b].*rank; });
  return out;
}

}  // namespace

const std::vector<Metric>& metrics() {
  static const std::vector<Metric> table = make_metrics();
  return table;
}

std::size_t metric_index(const std::string& name) {
  const std::vector<Metric>& m = metrics();
  for (std::size_t i = 0; i < m.size(); ++i)
    if (name == m[i].name) return i;
  std::string list;
  for (const Metric& x : m) list += (list.empty() ? "" : ", ") + std::string(x.name);
  throw std::invalid_argument("metric: unknown name '" + name + "'; metrics are [" + list + "]");
}

const std::vector<std::size_t>& cell_metrics() {
  static const std::vector<std::size_t> order = ranked(&Metric::cell_rank);
  return order;
}

const std::vector<std::size_t>& paired_metrics() {
  static const std::vector<std::size_t> order = ranked(&Metric::paired_rank);
  return order;
}

std::size_t window_metric() {
  static const std::size_t index = metric_index("window_kinetic_energy_J");
  return index;
}

}  // namespace quatasc::study
