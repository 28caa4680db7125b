#include <quatasc/assembly/repetition_report.hpp>

#include <quatasc/assembly/plots.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace quatasc::assembly {

namespace {

double median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::string fixed(double v, int digits) {
  if (!std::isfinite(v)) return "-";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, v);
  return buffer;
}

// Time in each named state over a run's visits [s] (a state visited twice adds up).
double time_in(const RunSummary& s, const std::string& state) {
  double t = 0.0;
  for (std::size_t i = 0; i < s.states.size(); ++i)
    if (s.states[i] == state) t += s.time_in_state_s[i];
  return t;
}

}  // namespace

std::vector<RepetitionRow> tabulate(const std::vector<PoseSeries>& series, std::vector<std::string>& state_names) {
  state_names.clear();
  std::size_t repeats = 0;
  for (const PoseSeries& p : series) repeats = std::max(repeats, p.repetitions.size());
  for (const PoseSeries& p : series)
    for (const RepetitionResult& r : p.repetitions)
      for (const std::string& s : r.summary.states)
        if (std::find(state_names.begin(), state_names.end(), s) == state_names.end() && s != "done")
          state_names.push_back(s);
  std::vector<RepetitionRow> rows;
  for (std::size_t k = 0; k < repeats; ++k) {
    RepetitionRow row;
    row.repetition = static_cast<int>(k + 1);
    row.mean_state_s.assign(state_names.size(), 0.0);
    std::vector<double> cycles, ratios, errors;
    for (const PoseSeries& p : series) {
      if (k >= p.repetitions.size()) continue;
      const RepetitionResult& r = p.repetitions[k];
      ++row.runs;
      row.max_peak_force_N = std::max(row.max_peak_force_N, r.summary.peak_force_N);
      if (std::isfinite(r.hole_error)) errors.push_back(r.hole_error * 1e3);
      for (const auto& f : r.speed_factors) {
        row.min_speed = std::min(row.min_speed, f.second);
        row.max_speed = std::max(row.max_speed, f.second);
      }
      row.margin_violations += static_cast<int>(r.margin_violations.size());
      if (!r.summary.success) continue;
      ++row.inserted;
      cycles.push_back(r.summary.cycle_time_s);
      for (std::size_t s = 0; s < state_names.size(); ++s) row.mean_state_s[s] += time_in(r.summary, state_names[s]);
      const RunSummary& first = p.repetitions.front().summary;
      if (first.success) ratios.push_back(r.summary.cycle_time_s / first.cycle_time_s);
    }
    double sum = 0.0;
    for (const double c : cycles) sum += c;
    row.mean_cycle_s = cycles.empty() ? std::nan("") : sum / static_cast<double>(cycles.size());
    row.median_cycle_s = median(cycles);
    row.max_cycle_s = cycles.empty() ? std::nan("") : *std::max_element(cycles.begin(), cycles.end());
    double rsum = 0.0;
    for (const double q : ratios) rsum += q;
    row.mean_ratio_to_first = ratios.empty() ? std::nan("") : rsum / static_cast<double>(ratios.size());
    for (double& t : row.mean_state_s) t = row.inserted ? t / row.inserted : std::nan("");
    row.median_hole_error_mm = median(errors);
    row.max_hole_error_mm = errors.empty() ? std::nan("") : *std::max_element(errors.begin(), errors.end());
    rows.push_back(row);
  }
  return rows;
}

std::string repetition_table(const std::vector<PoseSeries>& series) {
  std::vector<std::string> states;
  const std::vector<RepetitionRow> rows = tabulate(series, states);
  std::ostringstream t;
  t << "| rep | inserted | cycle mean [s] | median | max | vs rep 1 |";
  for (const std::string& s : states) t << ' ' << s << " [s] |";
  t << " hole error median / max [mm] | peak force max [N] | speed factor min / max | margin left |\n"
       "|---|---|---|---|---|---|";
  for (std::size_t s = 0; s < states.size(); ++s) t << "---|";
  t << "---|---|---|---|\n";
  for (const RepetitionRow& r : rows) {
    t << "| " << r.repetition << " | " << r.inserted << "/" << r.runs << " | " << fixed(r.mean_cycle_s, 2) << " | "
      << fixed(r.median_cycle_s, 2) << " | " << fixed(r.max_cycle_s, 2) << " | " << fixed(r.mean_ratio_to_first, 3)
      << " |";
    for (const double v : r.mean_state_s) t << ' ' << fixed(v, 2) << " |";
    t << ' ' << fixed(r.median_hole_error_mm, 2) << " / " << fixed(r.max_hole_error_mm, 2) << " | "
      << fixed(r.max_peak_force_N, 1) << " | "
      << (r.max_speed > 0 ? fixed(r.min_speed, 2) + " / " + fixed(r.max_speed, 2) : std::string("-")) << " | "
      << r.margin_violations << " |\n";
  }
  return t.str();
}

std::string write_repetition_report(const std::vector<PoseSeries>& series, const std::string& dir,
                                    const std::string& title) {
  namespace fs = std::filesystem;
  fs::create_directories(dir);
  const std::string csv = (fs::path(dir) / "repetitions.csv").string();
  {
    std::ofstream f(csv);
    if (!f) throw std::runtime_error(csv + ": cannot open for writing");
    f.precision(17);  // every double as it is: two series of one seed compare bit for bit
    f << "seed,repetition,learned,success,reason,cycle_time_s,peak_force_N,hole_offset_x_mm,hole_offset_y_mm,"
         "start_height_mm,true_hole_x_mm,true_hole_y_mm,hole_error_mm,max_feedforward";
    std::vector<std::string> states;
    tabulate(series, states);
    for (const std::string& s : states) f << ",t_" << s << "_s";
    f << ",speed_factors,dwells_s,margin_violations\n";
    for (const PoseSeries& p : series)
      for (const RepetitionResult& r : p.repetitions) {
        f << p.seed << ',' << r.repetition << ',' << (r.used_learning ? 1 : 0) << ',' << (r.summary.success ? 1 : 0)
          << ",\"" << r.summary.reason << "\"," << r.summary.cycle_time_s << ',' << r.summary.peak_force_N << ','
          << r.hole_offset.x() * 1e3 << ',' << r.hole_offset.y() * 1e3 << ',' << r.start_height * 1e3 << ','
          << r.true_hole.x() * 1e3 << ',' << r.true_hole.y() * 1e3 << ',' << r.hole_error * 1e3 << ','
          << r.max_feedforward;
        for (const std::string& s : states) f << ',' << time_in(r.summary, s);
        f << ",\"";
        for (std::size_t i = 0; i < r.speed_factors.size(); ++i)
          f << (i ? ";" : "") << r.speed_factors[i].first << '=' << r.speed_factors[i].second;
        f << "\",\"";
        for (std::size_t i = 0; i < r.dwells.size(); ++i)
          f << (i ? ";" : "") << r.dwells[i].first << '=' << r.dwells[i].second;
        f << "\",\"";
        for (std::size_t i = 0; i < r.margin_violations.size(); ++i) f << (i ? ";" : "") << r.margin_violations[i];
        f << "\"\n";
      }
    if (!f) throw std::runtime_error(csv + ": write failed");
  }
  const std::string table = repetition_table(series);
  const std::string md = (fs::path(dir) / "repetitions.md").string();
  {
    std::ofstream f(md);
    if (!f) throw std::runtime_error(md + ": cannot open for writing");
    f << title << "\n\n" << table;
    if (!f) throw std::runtime_error(md + ": write failed");
  }
  // The plot reads a small data file: one block per pose (faint), then the mean (bold).
  const std::string data = (fs::path(dir) / "cycle_time.dat").string();
  {
    std::ofstream f(data);
    if (!f) throw std::runtime_error(data + ": cannot open for writing");
    for (const PoseSeries& p : series) {
      for (const RepetitionResult& r : p.repetitions)
        if (r.summary.success) f << r.repetition << ' ' << r.summary.cycle_time_s << "\n";
      f << "\n\n";
    }
    if (!f) throw std::runtime_error(data + ": write failed");
  }
  std::vector<std::string> states;
  const std::vector<RepetitionRow> rows = tabulate(series, states);
  const std::string script = (fs::path(dir) / "cycle_time.gp").string();
  {
    std::ofstream f(script);
    if (!f) throw std::runtime_error(script + ": cannot open for writing");
    f << "set terminal pngcairo size 900,600 font 'Sans,11'\n"
         "set output '"
      << (fs::path(dir) / "cycle_time.png").string()
      << "'\n"
         "set grid\nset key top right\nset xlabel 'repetition'\nset ylabel 'cycle time [s]'\n"
         "set title noenhanced '"
      << title << "'\nset xtics 1\nset xrange [0.8:" << rows.size() + 0.2 << "]\nset yrange [0:*]\n"
      << "$mean << EOD\n";
    for (const RepetitionRow& r : rows)
      if (std::isfinite(r.mean_cycle_s)) f << r.repetition << ' ' << r.mean_cycle_s << "\n";
    f << "EOD\n"
         "plot '"
      << data << "' index 0:" << (series.empty() ? 0 : series.size() - 1)
      << " using 1:2 with linespoints lc rgb '#b0b0b0' pt 7 ps 0.4 notitle, \\\n"
         "     $mean using 1:2 with linespoints lc rgb '#c00000' lw 3 pt 7 ps 1.2 title 'mean of the inserted runs'\n"
         "unset output\n";
    if (!f) throw std::runtime_error(script + ": write failed");
  }
  run_gnuplot(script);
  return table;
}

}  // namespace quatasc::assembly
