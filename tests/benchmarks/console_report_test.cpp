// What `compare` tells a first reader: the console table keeps its columns apart for the
// longest registered names, and a sweep of few draws says it is a demonstration (compare.md
// and the console) and gives no verdict for a paired test of fewer than 10 pairs.

#include <quatasc/solvers/registry/registry.hpp>
#include <quatasc/study/names.hpp>
#include <quatasc/study/paired.hpp>
#include <quatasc/study/report.hpp>
#include <quatasc/study/results.hpp>
#include <quatasc/study/sweep.hpp>

#include <quatasc/assembly/run_summary.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace quatasc::study {
namespace {

namespace fs = std::filesystem;

std::string longest(const std::vector<std::string>& names) {
  return *std::max_element(names.begin(), names.end(),
                           [](const std::string& a, const std::string& b) { return a.size() < b.size(); });
}
std::string shortest(const std::vector<std::string>& names) {
  return *std::min_element(names.begin(), names.end(),
                           [](const std::string& a, const std::string& b) { return a.size() < b.size(); });
}

// Runs of a synthetic sweep (no simulation): every cell of solvers × weightings ×
// representations on seeds first_seed …, all successful, metrics growing with the seed.
std::vector<Run> sweep_runs(const std::vector<std::string>& solvers, const std::vector<std::string>& weightings,
                            const std::vector<std::string>& representations, int seeds, std::uint64_t first_seed = 1,
                            double scale = 1.0) {
  std::vector<Run> runs;
  int index = 0;
  for (const auto& representation : representations)
    for (const auto& weighting : weightings)
      for (const auto& solver : solvers)
        for (int s = 0; s < seeds; ++s) {
          RunSpec spec;
          spec.index = index;
          spec.solver = solver;
          spec.resolution = weighting;
          spec.representation = representation;
          spec.seed = first_seed + static_cast<std::uint64_t>(s);
          spec.uncertainty_scale = scale;
          assembly::RunSummary r;
          r.success = true;
          r.reason = "reached 'done'";
          r.uncertainty_scale = scale;
          r.cycle_time_s = 17.0 + 0.01 * index;
          r.kinetic_energy_J = 1234.5 + index;  // a wide number
          r.motion_base_rad = 0.1 * (s + 1) + 0.001 * index;
          r.motion_wrist_rad = 0.2 * (s + 1);
          r.solve_time_us.median = 0.3;
          runs.push_back(make_run(spec, r, 6));
          ++index;
        }
  return runs;
}

Results sweep(const std::vector<std::string>& solvers, const std::vector<std::string>& weightings,
              const std::vector<std::string>& representations, int seeds, std::uint64_t first_seed = 1,
              double scale = 1.0) {
  return summarize(sweep_runs(solvers, weightings, representations, seeds, first_seed, scale), 6);
}

// Start (left) or end (right) of each whitespace-separated field, in displayed characters.
struct Field {
  std::size_t begin, end;
};
std::vector<Field> fields(const std::string& line) {
  std::vector<Field> out;
  std::size_t column = 0;
  bool inside = false;
  for (const char c : line) {
    if ((static_cast<unsigned char>(c) & 0xC0) == 0x80) continue;  // a UTF-8 continuation byte
    if (c == ' ') {
      if (inside) out.back().end = column;
      inside = false;
    } else if (!inside) {
      out.push_back({column, column});
      inside = true;
    }
    ++column;
  }
  if (inside) out.back().end = column;
  return out;
}

TEST(ConsoleTable, KeepsItsColumnsForTheLongestRegisteredNames) {
  // The longest names from the registries (today active_set, manipulability, quaternion),
  // next to the shortest, so that a column sized for either would be seen.
  const std::vector<std::string> solvers{longest(quatasc::solvers::backend_names()),
                                         shortest(quatasc::solvers::backend_names())};
  const std::vector<std::string> redundancy{longest(valid_names(NameKind::kRedundancy)),
                                            shortest(valid_names(NameKind::kRedundancy))};
  const std::vector<std::string> representations{longest(valid_names(NameKind::kRepresentation)),
                                                 shortest(valid_names(NameKind::kRepresentation))};
  const Results results = sweep(solvers, redundancy, representations, 1);
  const std::vector<Cell>& cells = results.cells;
  ASSERT_EQ(cells.size(), 8u);
  const std::string table = console_table(results);
  std::vector<std::string> lines;
  std::istringstream in(table);
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  ASSERT_EQ(lines.size(), 1 + cells.size()) << table;
  const std::vector<Field> header = fields(lines[0]);
  ASSERT_EQ(header.size(), 9u) << lines[0];
  for (std::size_t r = 0; r < cells.size(); ++r) {
    const std::vector<Field> row = fields(lines[r + 1]);
    ASSERT_EQ(row.size(), 9u) << "the columns ran together:\n" << table;
    // Names start where their title starts; numbers end where their title ends.
    for (std::size_t c = 0; c < 3; ++c) EXPECT_EQ(row[c].begin, header[c].begin) << "column " << c << "\n" << table;
    for (std::size_t c = 3; c < 9; ++c) EXPECT_EQ(row[c].end, header[c].end) << "column " << c << "\n" << table;
    std::istringstream words(lines[r + 1]);
    std::string solver, weighting, representation;
    words >> solver >> weighting >> representation;
    EXPECT_EQ(solver, cells[r].solver);
    EXPECT_EQ(weighting, cells[r].resolution);
    EXPECT_EQ(representation, cells[r].representation);
  }
  // No column wider than it needs: the longest name is followed by the one separating space.
  const std::string& name = redundancy.front();
  EXPECT_NE(table.find(" " + name + " "), std::string::npos) << table;
  EXPECT_EQ(table.find(name + "  "), std::string::npos) << table;
}

std::string read(const fs::path& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

TEST(SmallSweep, TwoDrawsAreADemonstrationWithoutVerdicts) {
  const Results rows = sweep({"active_set"}, {"identity", "paper"}, {"quaternion"}, 2);
  const std::string note = demonstration_note(rows);
  EXPECT_NE(note.find("2 draws per cell (seeds 1–2) are a demonstration of the sweep, not a study"), std::string::npos)
      << note;
  EXPECT_NE(note.find("a paired test of fewer than 10 pairs gives no verdict"), std::string::npos) << note;
  EXPECT_NE(note.find("`quatasc-bench compare --seeds 500 --first-seed S` with a fresh S"), std::string::npos) << note;
  EXPECT_NE(note.find("(above 2 here)"), std::string::npos) << note;

  const fs::path dir = fs::path(testing::TempDir()) / "quatasc_small_sweep";
  fs::remove_all(dir);
  write_report(rows, dir.string());
  const std::string md = read(dir / "compare.md");
  EXPECT_NE(md.find("**" + note + "**"), std::string::npos) << md;
  // Every paired row has its n (2, or 0 for a metric these runs leave NaN) beside its
  // p-value and no verdict.
  const std::vector<PairedComparison>& paired = rows.paired;
  ASSERT_FALSE(paired.empty());
  std::size_t k = 0;
  for (std::size_t at = md.find("| weighting | identity | paper |"); at != std::string::npos;
       at = md.find("| weighting | identity | paper |", at + 1), ++k) {
    ASSERT_LT(k, paired.size());
    const std::string line = md.substr(at, md.find('\n', at) - at);
    EXPECT_NE(line.find("| " + paired[k].metric + " | " + std::to_string(paired[k].n) + " |"), std::string::npos)
        << line;
    EXPECT_NE(line.find(" (n = " + std::to_string(paired[k].n) + " < 10: no verdict) |"), std::string::npos) << line;
  }
  EXPECT_EQ(k, paired.size());
  EXPECT_EQ(paired[1].metric, "motion_wrist_rad");
  EXPECT_EQ(paired[1].n, 2);

  // At another uncertainty scale the study's command keeps it; one draw is "a draw".
  const std::string scaled = demonstration_note(sweep({"active_set"}, {"paper"}, {"quaternion"}, 1, 41, 2.0));
  EXPECT_NE(scaled.find("1 draw per cell (seed 41) is a demonstration"), std::string::npos) << scaled;
  EXPECT_NE(scaled.find("--first-seed S --uncertainty-scale 2`"), std::string::npos) << scaled;
}

TEST(SmallSweep, TenDrawsAreNoDemonstrationAndGetTheirTests) {
  const Results rows = sweep({"active_set"}, {"identity", "paper"}, {"quaternion"}, 10, 1001);
  EXPECT_EQ(demonstration_note(rows), "");
  const fs::path dir = fs::path(testing::TempDir()) / "quatasc_ten_draws";
  fs::remove_all(dir);
  write_report(rows, dir.string());
  const std::string md = read(dir / "compare.md");
  EXPECT_EQ(md.find("demonstration of the sweep"), std::string::npos) << md;
  // Base motion differs by 0.01 rad on every draw: a test of 10 pairs prints its p-value alone.
  const std::string row = "| weighting | identity | paper | active_set, quaternion | motion_base_rad | 10 |";
  const std::size_t at = md.find(row);
  ASSERT_NE(at, std::string::npos) << md;
  const std::string line = md.substr(at, md.find('\n', at) - at);
  EXPECT_EQ(line.find("no verdict"), std::string::npos) << line;
  // Mixed: a cell with 9 draws beside cells with 10 is still a demonstration.
  std::vector<study::Run> runs = sweep_runs({"active_set"}, {"identity", "paper"}, {"quaternion"}, 10, 1001);
  runs.pop_back();
  const Results fewer = summarize(runs, 6);
  EXPECT_NE(demonstration_note(fewer).find("9–10 draws per cell (seeds 1001–1010) are a demonstration"),
            std::string::npos)
      << demonstration_note(fewer);
}

}  // namespace
}  // namespace quatasc::study
