// The `priority` and `level_residuals` sections of .qp files, the writer, to_hierarchy,
// and one malformed variant per new error with its "file:line: field: what" message.

#include <quatasc/qp/qp_file.hpp>

#include "support/text_inputs.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

namespace quatasc {
namespace {

// Two variables, a hard bound row, a hard equality, a level-1 and two level-2 rows.
const std::string kHier =
    "name H1\n"               // 1
    "n 2\n"                   // 2
    "m 5\n"                   // 3
    "P 2\n"                   // 4
    "0 0 1\n"                 // 5
    "1 1 2\n"                 // 6
    "q\n"                     // 7
    "0.5 -1\n"                // 8
    "r 3\n"                   // 9
    "A 7\n"                   // 10
    "0 0 1\n"                 // 11
    "1 0 1\n"                 // 12
    "1 1 1\n"                 // 13
    "2 0 1\n"                 // 14
    "3 1 1\n"                 // 15
    "4 0 2\n"                 // 16
    "4 1 -1\n"                // 17
    "l\n"                     // 18
    "-1 1 2 -inf 0\n"         // 19
    "u\n"                     // 20
    "1 1 2 0.5 inf\n"         // 21
    "priority\n"              // 22
    "0 0 1 2 2\n"             // 23
    "objective 4.25\n"        // 24
    "level_residuals 1 0\n";  // 25

qp::QpFile parse(const std::string& text) {
  std::istringstream in(text);
  return qp::parse_qp(in, "H1.qp");
}

using test::replace_first;

std::string error_of(const std::string& text) {
  return test::error_of<std::runtime_error>([&] { parse(text); });
}

TEST(QpFileHierarchy, ParsesPriorityAndLevelResiduals) {
  const qp::QpFile f = parse(kHier);
  ASSERT_TRUE(f.has_priority);
  EXPECT_EQ(f.priority, (std::vector<int>{0, 0, 1, 2, 2}));
  EXPECT_EQ(f.levels(), 2);
  ASSERT_EQ(f.level_residuals.size(), 2);
  EXPECT_EQ(f.level_residuals[0], 1.0);
  EXPECT_EQ(f.level_residuals[1], 0.0);
  EXPECT_EQ(f.objective, 4.25);
  // Both optional: a file without them is an ordinary QP, with priority but no residuals too.
  const qp::QpFile plain =
      parse(replace_first(replace_first(kHier, "priority\n0 0 1 2 2\n", ""), "level_residuals 1 0\n", ""));
  EXPECT_FALSE(plain.has_priority);
  EXPECT_EQ(plain.level_residuals.size(), 0);
  const qp::QpFile no_residuals = parse(replace_first(kHier, "level_residuals 1 0\n", ""));
  EXPECT_TRUE(no_residuals.has_priority);
  EXPECT_EQ(no_residuals.level_residuals.size(), 0);
}

TEST(QpFileHierarchy, ToHierarchyKeepsLevelsAndTurnsHardSingleVariableRowsIntoBounds) {
  const qp::Hierarchy h = qp::to_hierarchy(parse(kHier));
  ASSERT_EQ(h.n(), 2);
  // Row 0 (hard, x0 in [-1, 1]) became a bound; row 2 (x0 = 2) is soft and stays a row.
  EXPECT_EQ(h.x_lower[0], -1.0);
  EXPECT_EQ(h.x_upper[0], 1.0);
  EXPECT_EQ(h.row_level, (std::vector<int>{0, 1, 2, 2}));
  EXPECT_EQ(h.A(0, 0), 1.0);
  EXPECT_EQ(h.A(0, 1), 1.0);
  EXPECT_EQ(h.row_lower[0], 1.0);
  EXPECT_EQ(h.row_upper[2], 0.5);
  EXPECT_EQ(h.row_lower[2], -qp::kInf);
  EXPECT_EQ(h.A(3, 0), 2.0);
  EXPECT_EQ(h.A(3, 1), -1.0);
  EXPECT_EQ(h.H(1, 1), 2.0);
  EXPECT_EQ(h.g[0], 0.5);
  EXPECT_TRUE(h.hessian_is_diagonal);
  EXPECT_EQ(h.levels(), 2);
  // Level residual at x = (1, 0): level 1 row x0 = 2 misses by 1; level 2 rows hold.
  EXPECT_EQ(qp::level_residual(h, Eigen::Vector2d(1, 0), 1), 1.0);
  EXPECT_EQ(qp::level_residual(h, Eigen::Vector2d(1, 0), 2), 0.0);
  EXPECT_EQ(qp::hard_violation(h, Eigen::Vector2d(1, 0)), 0.0);
  // At x = (2, 0.5): x0 + x1 = 1 misses by 1.5, the bound x0 <= 1 by 1: the largest is 1.5.
  EXPECT_EQ(qp::hard_violation(h, Eigen::Vector2d(2, 0.5)), 1.5);
}

TEST(QpFileHierarchy, WriterRoundTripsBitForBit) {
  qp::QpFile f = parse(kHier);
  f.q[0] = 0.1 + 0.2;  // not exactly representable in few digits
  f.level_residuals[0] = 1.0 / 3.0;
  std::ostringstream out;
  qp::write_qp(out, f);
  const qp::QpFile back = parse(out.str());
  EXPECT_EQ(back.name, f.name);
  EXPECT_EQ(back.P, f.P);
  EXPECT_EQ(back.q, f.q);
  EXPECT_EQ(back.r, f.r);
  EXPECT_EQ(back.A, f.A);
  EXPECT_EQ(back.l, f.l);
  EXPECT_EQ(back.u, f.u);
  EXPECT_EQ(back.priority, f.priority);
  EXPECT_EQ(back.objective, f.objective);
  EXPECT_EQ(back.level_residuals, f.level_residuals);
  // An infeasible reference without residuals, and a file without priority.
  f.objective = qp::kInf;
  f.level_residuals.resize(0);
  std::ostringstream out2;
  qp::write_qp(out2, f);
  EXPECT_TRUE(parse(out2.str()).reference_infeasible());
  f.has_priority = false;
  f.priority.clear();
  std::ostringstream out3;
  qp::write_qp(out3, f);
  EXPECT_FALSE(parse(out3.str()).has_priority);
  EXPECT_THROW(qp::write_qp_file("/nonexistent-dir/x.qp", f), std::runtime_error);
}

TEST(QpFileHierarchy, MalformedPrioritySectionsNameFileLineAndField) {
  struct Case {
    const char* what;
    std::string text, message;
  };
  const std::vector<Case> cases = {
      {"too few levels", replace_first(kHier, "0 0 1 2 2\n", "0 0 1 2\n"),
       "H1.qp:23: priority: expected 5 levels (one per row), got 4"},
      {"negative level", replace_first(kHier, "0 0 1 2 2\n", "0 0 -1 2 2\n"),
       "H1.qp:23: priority[2]: level -1 outside [0, 1000] (0 hard, k >= 1 soft level k)"},
      {"not an integer", replace_first(kHier, "0 0 1 2 2\n", "0 0 1.5 2 2\n"),
       "H1.qp:23: priority[2]: expected an integer, got '1.5'"},
      {"huge level", replace_first(kHier, "0 0 1 2 2\n", "0 0 1 2 99999\n"),
       "H1.qp:23: priority[4]: level 99999 outside [0, 1000] (0 hard, k >= 1 soft level k)"},
      {"priority with a value", replace_first(kHier, "priority\n", "priority 2\n"),
       "H1.qp:22: priority: expected 'priority' alone on its line, got 'priority 2'"},
      {"truncated after priority", kHier.substr(0, kHier.find("0 0 1 2 2")),
       "H1.qp:23: priority: unexpected end of file, expected a line of 5 levels"},
      {"priority before u",
       replace_first(replace_first(kHier, "priority\n0 0 1 2 2\n", ""), "u\n", "priority\n0 0 1 2 2\nu\n"),
       "H1.qp:20: u: expected 'u', got 'priority'"},
      {"residuals without priority", replace_first(kHier, "priority\n0 0 1 2 2\n", ""),
       "H1.qp:23: level_residuals: only allowed in a file with a 'priority' section"},
      {"too few residuals", replace_first(kHier, "level_residuals 1 0", "level_residuals 1"),
       "H1.qp:25: level_residuals: expected 2 values (one per level 1..2), got 1"},
      {"negative residual", replace_first(kHier, "level_residuals 1 0", "level_residuals 1 -0.5"),
       "H1.qp:25: level_residuals[1]: a sum of squares cannot be negative, got '-0.5'"},
      {"inf residual", replace_first(kHier, "level_residuals 1 0", "level_residuals inf 0"),
       "H1.qp:25: level_residuals[0]: expected a finite number, got 'inf'"},
      {"NaN residual", replace_first(kHier, "level_residuals 1 0", "level_residuals 1 nan"),
       "H1.qp:25: level_residuals[1]: NaN is not allowed"},
      {"content after residuals", kHier + "x\n",
       "H1.qp:26: level_residuals: unexpected content after the last section: 'x'"},
      {"residuals before objective",
       replace_first(replace_first(kHier, "level_residuals 1 0\n", ""), "objective 4.25\n",
                     "level_residuals 1 0\nobjective 4.25\n"),
       "H1.qp:24: objective: expected 'objective <value>', got 'level_residuals 1 0'"},
  };
  for (const auto& c : cases) EXPECT_EQ(error_of(c.text), c.message) << c.what;
}

}  // namespace
}  // namespace quatasc
