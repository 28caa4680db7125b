#include <quatasc/study/paired.hpp>

#include <quatasc/assembly/run_summary.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <stdexcept>

namespace quatasc::bench {

namespace stats = assembly::stats;

const std::vector<std::string>& paired_metrics() {
  static const std::vector<std::string> metrics{"motion_wrist_rad",        "motion_base_rad",
                                                "kinetic_energy_J",        "cycle_time_s",
                                                "max_qdot_jump",           "peak_force_N",
                                                "window_motion_wrist_rad", "window_motion_base_rad",
                                                "window_kinetic_energy_J", "min_joint_limit_distance_rad",
                                                "min_manipulability"};
  return metrics;
}

namespace {

constexpr std::array<const char*, 3> kFactors{"solver", "weighting", "representation"};

using Levels = std::array<std::string, 3>;  // solver, weighting, representation

std::string key(const Levels& l) { return l[0] + "\t" + l[1] + "\t" + l[2]; }

struct Cell {
  std::vector<std::string> seeds;          // in row order
  std::map<std::string, std::size_t> row;  // seed -> row
};

// The pairs of one factor with the other two fixed, in the sweep's order: the fixed
// factors nest as the grid does (representation outermost, then weighting, then solver).
void compare_factor(std::size_t factor, const std::array<std::vector<std::string>, 3>& levels,
                    const std::map<std::string, Cell>& cells, const Table& rows, std::vector<PairedComparison>& out) {
  std::vector<std::size_t> fixed;
  for (std::size_t f : {std::size_t{2}, std::size_t{1}, std::size_t{0}})
    if (f != factor) fixed.push_back(f);
  for (const auto& outer : levels[fixed[0]])
    for (const auto& inner : levels[fixed[1]])
      for (std::size_t i = 0; i < levels[factor].size(); ++i)
        for (std::size_t j = i + 1; j < levels[factor].size(); ++j) {
          Levels la, lb;
          la[fixed[0]] = lb[fixed[0]] = outer;
          la[fixed[1]] = lb[fixed[1]] = inner;
          la[factor] = levels[factor][i];
          lb[factor] = levels[factor][j];
          const auto ca = cells.find(key(la)), cb = cells.find(key(lb));
          if (ca == cells.end() || cb == cells.end()) continue;
          PairedComparison base;
          base.factor = kFactors[factor];
          base.a = la[factor];
          base.b = lb[factor];
          Levels shown = la;
          shown[factor].clear();
          base.solver = shown[0];
          base.weighting = shown[1];
          base.representation = shown[2];

          // The draws both cells ran, in a's row order.
          std::vector<std::pair<std::size_t, std::size_t>> common;
          for (const auto& seed : ca->second.seeds) {
            const auto it = cb->second.row.find(seed);
            if (it != cb->second.row.end()) common.emplace_back(ca->second.row.at(seed), it->second);
          }
          const auto ok = [&](std::size_t r) { return rows.at(r, "success") == "true"; };

          stats::PairedOutcomes outcomes;
          for (const auto& [ra, rb] : common) {
            const bool sa = ok(ra), sb = ok(rb);
            (sa ? (sb ? outcomes.both : outcomes.a_only) : (sb ? outcomes.b_only : outcomes.neither)) += 1;
          }
          const stats::RateDifference rate = stats::rate_difference(outcomes);
          PairedComparison c = base;
          c.metric = "success_rate";
          c.n = rate.n;
          c.median_difference = rate.difference;
          c.hodges_lehmann = std::nan("");
          c.ci = rate.ci;
          c.p_value = rate.p_value;
          out.push_back(c);

          for (const auto& metric : paired_metrics()) {
            std::vector<double> d;
            for (const auto& [ra, rb] : common) {
              if (!ok(ra) || !ok(rb)) continue;
              const double va = rows.number(ra, metric), vb = rows.number(rb, metric);
              if (std::isfinite(va) && std::isfinite(vb)) d.push_back(vb - va);
            }
            const stats::PairedDifference p = stats::paired_difference(d);
            PairedComparison m = base;
            m.metric = metric;
            m.n = p.n;
            m.median_difference = p.median_difference;
            m.hodges_lehmann = p.hodges_lehmann;
            m.ci = p.ci;
            m.p_value = p.p_value;
            out.push_back(m);
          }
        }
}

std::string g(double v, const char* format = "%.4g") {
  if (std::isnan(v)) return "–";
  if (std::isinf(v)) return v > 0 ? "∞" : "−∞";
  char buf[40];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

std::string json_number(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

}  // namespace

std::vector<PairedComparison> paired_comparisons(const Table& rows) {
  std::array<std::vector<std::string>, 3> levels;
  std::map<std::string, Cell> cells;
  for (std::size_t r = 0; r < rows.rows.size(); ++r) {
    Levels l;
    for (std::size_t f = 0; f < 3; ++f) {
      l[f] = rows.at(r, kFactors[f]);
      if (std::find(levels[f].begin(), levels[f].end(), l[f]) == levels[f].end()) levels[f].push_back(l[f]);
    }
    Cell& cell = cells[key(l)];
    const std::string& seed = rows.at(r, "seed");
    if (!cell.row.emplace(seed, r).second)
      throw std::runtime_error("paired comparisons: cell " + l[0] + "/" + l[1] + "/" + l[2] + " has seed " + seed +
                               " twice");
    cell.seeds.push_back(seed);
  }
  std::vector<PairedComparison> out;
  for (std::size_t f = 0; f < 3; ++f) compare_factor(f, levels, cells, rows, out);
  return out;
}

void write_paired_markdown(std::ostream& f, const std::vector<PairedComparison>& paired) {
  f << "## Paired comparisons\n\n"
       "Every two cells that differ in one factor, compared on the draws (seeds) both ran: a seed is the same case "
       "pose, grasp and sensor bias in every cell. For a measure, n counts the draws on which both cells succeeded "
       "(failed runs are left out), the difference is b − a per draw, and the table gives the median difference, "
       "the Hodges–Lehmann estimate (median of the Walsh averages) with its distribution-free 95 % interval, and "
       "the two-sided Wilcoxon signed-rank p-value (zeros dropped; exact for n ≤ "
    << stats::kExactSignedRankMax
    << ", normal approximation with tie and continuity correction above; ±∞: no 95 % interval exists for n ≤ 5). "
       "For the success rate, n counts the common draws, the difference is p_b − p_a with Newcombe's paired "
       "score interval (method 10) and the exact McNemar p-value. No correction for multiple comparisons is "
       "applied: read a p-value as one of many. A test of fewer than "
    << kMinPairsForVerdict
    << " pairs gives no verdict: its p column says so beside the p-value and its n (a demonstration's 2 draws "
       "decide nothing).\n\n";
  f << "| factor | a | b | fixed | metric | n | median b − a | HL | 95 % CI | p |\n"
       "|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& c : paired) {
    std::string fixed;
    for (const std::string* s : {&c.solver, &c.weighting, &c.representation})
      if (!s->empty()) fixed += (fixed.empty() ? "" : ", ") + *s;
    f << "| " << c.factor << " | " << c.a << " | " << c.b << " | " << fixed << " | " << c.metric << " | " << c.n
      << " | " << g(c.median_difference) << " | " << g(c.hodges_lehmann) << " | [" << g(c.ci.lo) << ", " << g(c.ci.hi)
      << "] | " << g(c.p_value, "%.3g");
    if (c.n < kMinPairsForVerdict) f << " (n = " << c.n << " < " << kMinPairsForVerdict << ": no verdict)";
    f << " |\n";
  }
}

void write_paired_json(std::ostream& f, const std::vector<PairedComparison>& paired) {
  f << "[\n";
  for (std::size_t i = 0; i < paired.size(); ++i) {
    const PairedComparison& c = paired[i];
    const bool rate = c.metric == "success_rate";
    f << "    {\"factor\": " << assembly::json_quote(c.factor) << ", \"a\": " << assembly::json_quote(c.a)
      << ", \"b\": " << assembly::json_quote(c.b);
    for (const auto& [name, value] : {std::pair<const char*, const std::string*>{"solver", &c.solver},
                                      {"weighting", &c.weighting},
                                      {"representation", &c.representation}})
      if (!value->empty()) f << ", \"" << name << "\": " << assembly::json_quote(*value);
    f << ", \"metric\": " << assembly::json_quote(c.metric) << ", \"n\": " << c.n
      << ", \"median_difference\": " << json_number(c.median_difference);
    if (!rate) f << ", \"hodges_lehmann\": " << json_number(c.hodges_lehmann);
    f << ", \"ci\": [" << json_number(c.ci.lo) << ", " << json_number(c.ci.hi) << "], \"interval\": \""
      << (rate ? "newcombe_paired" : "hodges_lehmann") << "\", \"p_value\": " << json_number(c.p_value)
      << ", \"test\": \"" << (rate ? "mcnemar_exact" : "wilcoxon_signed_rank") << "\"}"
      << (i + 1 < paired.size() ? ",\n" : "\n");
  }
  f << "  ]";
}

}  // namespace quatasc::bench
