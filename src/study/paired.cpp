#include <quatasc/study/paired.hpp>

#include <quatasc/study/metrics.hpp>
#include <quatasc/study/results.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <stdexcept>

namespace quatasc::study {

namespace {

// compare.csv's names of the factors (the resolution axis is its "weighting" column).
constexpr std::array<const char*, 3> kFactors{"solver", "weighting", "representation"};

using Levels = std::array<std::string, 3>;  // solver, resolution, representation

std::string key(const Levels& l) { return l[0] + "\t" + l[1] + "\t" + l[2]; }

Levels levels_of(const Run& r) { return {r.solver, r.resolution, r.representation}; }

struct CellRuns {
  std::vector<std::uint64_t> seeds;             // in run order
  std::map<std::uint64_t, const Run*> by_seed;  // seed -> run
};

// The pairs of one factor with the other two fixed, in the sweep's order: the fixed
// factors nest as the grid does (representation outermost, then resolution, then solver).
void compare_factor(std::size_t factor, const std::array<std::vector<std::string>, 3>& levels,
                    const std::map<std::string, CellRuns>& cells, std::vector<PairedComparison>& out) {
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
          base.resolution = shown[1];
          base.representation = shown[2];

          // The draws both cells ran, in a's run order.
          std::vector<std::pair<const Run*, const Run*>> common;
          for (const auto seed : ca->second.seeds) {
            const auto it = cb->second.by_seed.find(seed);
            if (it != cb->second.by_seed.end()) common.emplace_back(ca->second.by_seed.at(seed), it->second);
          }

          stats::PairedOutcomes outcomes;
          for (const auto& [ra, rb] : common) {
            const bool sa = ra->success, sb = rb->success;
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

          for (const std::size_t metric : paired_metrics()) {
            std::vector<double> d;
            for (const auto& [ra, rb] : common) {
              if (!ra->success || !rb->success) continue;
              const double va = ra->values[metric], vb = rb->values[metric];
              if (std::isfinite(va) && std::isfinite(vb)) d.push_back(vb - va);
            }
            const stats::PairedDifference p = stats::paired_difference(d);
            PairedComparison m = base;
            m.metric = metrics()[metric].name;
            m.n = p.n;
            m.median_difference = p.median_difference;
            m.hodges_lehmann = p.hodges_lehmann;
            m.ci = p.ci;
            m.p_value = p.p_value;
            out.push_back(m);
          }
        }
}

}  // namespace

std::vector<PairedComparison> paired_comparisons(const std::vector<Run>& runs) {
  std::array<std::vector<std::string>, 3> levels;
  std::map<std::string, CellRuns> cells;
  for (const Run& r : runs) {
    const Levels l = levels_of(r);
    for (std::size_t f = 0; f < 3; ++f)
      if (std::find(levels[f].begin(), levels[f].end(), l[f]) == levels[f].end()) levels[f].push_back(l[f]);
    CellRuns& cell = cells[key(l)];
    if (!cell.by_seed.emplace(r.seed, &r).second)
      throw std::runtime_error("paired comparisons: cell " + l[0] + "/" + l[1] + "/" + l[2] + " has seed " +
                               std::to_string(r.seed) + " twice");
    cell.seeds.push_back(r.seed);
  }
  std::vector<PairedComparison> out;
  for (std::size_t f = 0; f < 3; ++f) compare_factor(f, levels, cells, out);
  return out;
}

}  // namespace quatasc::study
