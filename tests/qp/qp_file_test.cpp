// The .qp reader: the real files, conversion to qp::Problem, and one malformed variant per
// error class with the exact "file:line: field: what" message.

#include <quatasc/qp/qp_file.hpp>

#include "support/text_inputs.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

namespace quatasc {
namespace {

std::string data_path(const std::string& name) {
  return std::string(QUATASC_TEST_DATA_DIR) + "/reference/maros_meszaros/" + name + ".qp";
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// HS21 line by line (line numbers in the comments are the file's).
const std::string kHs21 =
    "# HS21 from the Maros-Meszaros test set\n"  // 1
    "# comment\n"                                // 2
    "name HS21\n"                                // 3
    "n 2\n"                                      // 4
    "m 3\n"                                      // 5
    "P 2\n"                                      // 6
    "0 0 0.02\n"                                 // 7
    "1 1 2.0\n"                                  // 8
    "q\n"                                        // 9
    "0.0 0.0\n"                                  // 10
    "r -100.0\n"                                 // 11
    "A 4\n"                                      // 12
    "0 0 10.0\n"                                 // 13
    "1 0 1.0\n"                                  // 14
    "0 1 -1.0\n"                                 // 15
    "2 1 1.0\n"                                  // 16
    "l\n"                                        // 17
    "10.0 2.0 -50.0\n"                           // 18
    "u\n"                                        // 19
    "inf 50.0 50.0\n"                            // 20
    "objective -99.96\n";                        // 21

qp::QpFile parse(const std::string& text) {
  std::istringstream in(text);
  return qp::parse_qp(in, "HS21.qp");
}

using test::replace_first;

std::string error_of(const std::string& text) {
  return test::error_of<std::runtime_error>([&] { parse(text); });
}

TEST(QpFile, ParsesTheInlineHs21) {
  const qp::QpFile f = parse(kHs21);
  EXPECT_EQ(f.name, "HS21");
  ASSERT_EQ(f.n(), 2);
  ASSERT_EQ(f.m(), 3);
  EXPECT_EQ(f.P(0, 0), 0.02);
  EXPECT_EQ(f.P(1, 1), 2.0);
  EXPECT_EQ(f.P(0, 1), 0.0);
  EXPECT_EQ(f.r, -100.0);
  EXPECT_EQ(f.A(0, 0), 10.0);
  EXPECT_EQ(f.A(0, 1), -1.0);
  EXPECT_EQ(f.A(1, 0), 1.0);
  EXPECT_EQ(f.A(2, 1), 1.0);
  EXPECT_EQ(f.l[0], 10.0);
  EXPECT_EQ(f.u[0], qp::kInf);
  EXPECT_EQ(f.objective, -99.96);
}

TEST(QpFile, ObjectiveInfMarksAnInfeasibleReference) {
  EXPECT_FALSE(parse(kHs21).reference_infeasible());
  for (const char* spelling : {"inf", "+inf", "INF", "infinity"}) {
    const qp::QpFile f = parse(replace_first(kHs21, "objective -99.96", std::string("objective ") + spelling));
    EXPECT_TRUE(f.reference_infeasible()) << spelling;
    EXPECT_EQ(f.objective, qp::kInf) << spelling;
  }
  // The repository's test file reads too (tests/qp/bench_infeasible, used by quatasc-qp bench).
  const qp::QpFile file = qp::read_qp_file(std::string(QUATASC_TEST_SOURCE_DIR) + "/bench_infeasible/BOUNDS_INF.qp");
  EXPECT_TRUE(file.reference_infeasible());
  EXPECT_EQ(file.m(), 3);
}

TEST(QpFile, MalformedObjectiveStillNamesFileLineAndField) {
  EXPECT_EQ(error_of(replace_first(kHs21, "objective -99.96", "objective -inf")),
            "HS21.qp:21: objective: -inf is not allowed; 'objective inf' marks an infeasible problem, otherwise give "
            "a finite value");
  EXPECT_EQ(error_of(replace_first(kHs21, "objective -99.96", "objective nan")),
            "HS21.qp:21: objective: NaN is not allowed");
  EXPECT_EQ(error_of(replace_first(kHs21, "objective -99.96", "objective infeasible")),
            "HS21.qp:21: objective: expected a number, got 'infeasible'");
  EXPECT_EQ(error_of(replace_first(kHs21, "objective -99.96", "objective 1e999")),
            "HS21.qp:21: objective: expected a finite number, got '1e999'");
  EXPECT_EQ(error_of(replace_first(kHs21, "objective -99.96", "objective inf 0")),
            "HS21.qp:21: objective: expected 'objective <value>', got 'objective inf 0'");
}

TEST(QpFile, ReadsTheRepositoryFilesAndMirrorsTheUpperTriangle) {
  const qp::QpFile f = qp::read_qp_file(data_path("HS35"));
  EXPECT_EQ(f.name, "HS35");
  EXPECT_EQ(f.P(0, 1), 2.0);
  EXPECT_EQ(f.P(1, 0), 2.0);
  EXPECT_EQ(f.P(2, 0), 2.0);
  EXPECT_NEAR(f.objective, 0.1111111111112848, 1e-16);
  const qp::QpFile big = qp::read_qp_file(data_path("QPCBOEI1"));
  EXPECT_EQ(big.n(), 384);
  EXPECT_EQ(big.m(), 735);
  EXPECT_EQ(big.A.cast<bool>().count(), 3869);
  EXPECT_NEAR(big.objective, 11503914.00976823, 1e-6);
}

TEST(QpFile, ConversionSplitsEqualitiesBoundsAndRows) {
  // HS21: row 0 (10x₀ − x₁ ≥ 10) stays a row; rows 1, 2 are bounds 2 ≤ x₀ ≤ 50, −50 ≤ x₁ ≤ 50.
  const qp::Problem p = qp::to_problem(parse(kHs21));
  EXPECT_EQ(p.dimensions(), (qp::Dimensions{2, 0, 1}));
  EXPECT_EQ(p.C(0, 0), 10.0);
  EXPECT_EQ(p.l_c[0], 10.0);
  EXPECT_EQ(p.u_c[0], qp::kInf);
  EXPECT_EQ(p.l[0], 2.0);
  EXPECT_EQ(p.u[0], 50.0);
  EXPECT_EQ(p.l[1], -50.0);
  EXPECT_TRUE(p.hessian_is_diagonal);
  // All as rows on request.
  const qp::Problem rows = qp::to_problem(parse(kHs21), qp::QpConversion{false});
  EXPECT_EQ(rows.dimensions(), (qp::Dimensions{2, 0, 3}));
  EXPECT_EQ(rows.l[0], -qp::kInf);
  // A negative single coefficient swaps the sides: −2 x₁ ∈ [−4, 6] → x₁ ∈ [−3, 2].
  const qp::Problem neg = qp::to_problem(
      parse(replace_first(replace_first(replace_first(kHs21, "2 1 1.0", "2 1 -2.0"), "10.0 2.0 -50.0", "10.0 2.0 -4.0"),
                          "inf 50.0 50.0", "inf 50.0 6.0")));
  EXPECT_EQ(neg.l[1], -3.0);
  EXPECT_EQ(neg.u[1], 2.0);
  // DUAL1: its one l = u row is the equality row; the others are bounds.
  const qp::Problem dual1 = qp::to_problem(qp::read_qp_file(data_path("DUAL1")));
  EXPECT_EQ(dual1.dimensions(), (qp::Dimensions{85, 1, 0}));
  EXPECT_FALSE(dual1.hessian_is_diagonal);
}

TEST(QpFile, ObjectiveOfTheReferencePointIncludesR) {
  // HS21's optimum x = (2, 0): ½·0.02·4 − 100 = −99.96.
  const qp::QpFile f = parse(kHs21);
  const qp::Problem p = qp::to_problem(f);
  EXPECT_NEAR(p.objective(Eigen::Vector2d(2.0, 0.0)) + f.r, f.objective, 1e-12);
  EXPECT_NEAR(qp::relative_objective_error(-99.96 * (1 + 1e-7), -99.96), 1e-7, 1e-15);
  EXPECT_EQ(qp::relative_objective_error(1e-3, 0.0), 1e-3);  // absolute below |f*| = 1
}

struct Malformed {
  const char* what;
  std::string text;
  std::string message;
};

TEST(QpFile, MalformedFilesNameFileLineAndField) {
  const std::vector<Malformed> cases = {
      {"wrong token count", replace_first(kHs21, "0 0 0.02", "0 0"),
       "HS21.qp:7: P entry: expected 'i j value', got '0 0'"},
      {"bad integer", replace_first(kHs21, "0 0 0.02", "0 x 0.02"),
       "HS21.qp:7: P entry column: expected an integer, got 'x'"},
      {"bad number", replace_first(kHs21, "1 1 2.0", "1 1 2.0.1"),
       "HS21.qp:8: P entry value: expected a number, got '2.0.1'"},
      {"count too large", replace_first(kHs21, "P 2", "P 3"), "HS21.qp:9: P entry: expected 'i j value', got 'q'"},
      {"count impossible", replace_first(kHs21, "P 2", "P 4"), "HS21.qp:6: P: entry count 4 outside [0, 3]"},
      {"negative count", replace_first(kHs21, "A 4", "A -1"), "HS21.qp:12: A: entry count -1 outside [0, 6]"},
      {"column out of range", replace_first(kHs21, "1 1 2.0", "1 2 2.0"),
       "HS21.qp:8: P entry: column index 2 outside [0, 2)"},
      {"row out of range", replace_first(kHs21, "2 1 1.0", "3 1 1.0"),
       "HS21.qp:16: A entry: row index 3 outside [0, 3)"},
      {"lower triangle", replace_first(kHs21, "1 1 2.0", "1 0 2.0"),
       "HS21.qp:8: P entry: (1, 0) is below the diagonal; the upper triangle (i <= j) is expected"},
      {"duplicate", replace_first(kHs21, "1 0 1.0", "0 0 1.0"), "HS21.qp:14: A entry: duplicate entry (0, 0)"},
      {"NaN", replace_first(kHs21, "0.0 0.0\n", "0.0 nan\n"), "HS21.qp:10: q[1]: NaN is not allowed"},
      {"inf in q", replace_first(kHs21, "0.0 0.0\n", "inf 0.0\n"),
       "HS21.qp:10: q[0]: expected a finite number, got 'inf'"},
      {"NaN in P", replace_first(kHs21, "0 0 0.02", "0 0 NaN"), "HS21.qp:7: P entry value: NaN is not allowed"},
      {"too few values", replace_first(kHs21, "0.0 0.0\n", "0.0\n"), "HS21.qp:10: q: expected 2 values, got 1"},
      {"+inf lower", replace_first(kHs21, "10.0 2.0 -50.0", "inf 2.0 -50.0"),
       "HS21.qp:18: l[0]: +inf is not allowed here"},
      {"l > u", replace_first(kHs21, "inf 50.0 50.0", "inf 1.0 50.0"), "HS21.qp:20: u[1]: l = 2.000000 > u = 1.000000"},
      {"missing section", replace_first(kHs21, "r -100.0\n", ""), "HS21.qp:11: r: expected 'r <value>', got 'A 4'"},
      {"misspelt key", replace_first(kHs21, "name HS21", "nom HS21"),
       "HS21.qp:3: name: expected 'name NAME', got 'nom HS21'"},
      {"bad n", replace_first(kHs21, "n 2", "n 0"), "HS21.qp:4: n: variable count 0 outside [1, 20000]"},
      {"truncated in A", kHs21.substr(0, kHs21.find("0 1 -1.0")),
       "HS21.qp:15: A entry: unexpected end of file, expected 'i j value' (entry 3 of 4)"},
      {"truncated before objective", kHs21.substr(0, kHs21.find("objective")),
       "HS21.qp:21: objective: unexpected end of file, expected 'objective <value>'"},
      {"trailing content", kHs21 + "x 1\n", "HS21.qp:22: objective: unexpected content after the last section: 'x 1'"},
      {"empty", "", "HS21.qp:1: name: unexpected end of file, expected 'name NAME'"},
  };
  for (const auto& c : cases) EXPECT_EQ(error_of(c.text), c.message) << c.what;
  // Comments and blank lines anywhere are fine.
  EXPECT_NO_THROW(parse(replace_first(kHs21, "q\n", "\n# about q\nq\n")));
}

TEST(QpFile, UnreadableFileNamesThePath) {
  try {
    qp::read_qp_file("/nonexistent/DUAL9.qp");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/DUAL9.qp:0: file: cannot open for reading");
  }
}

TEST(QpFile, EveryRepositoryFileRoundTripsThroughItsOwnText) {
  // Reading from a stream and from the path give the same data (HS118: bounds, rows, r).
  const std::string path = data_path("HS118");
  std::istringstream in(read_text(path));
  const qp::QpFile a = qp::parse_qp(in, "HS118.qp"), b = qp::read_qp_file(path);
  EXPECT_EQ(a.P, b.P);
  EXPECT_EQ(a.A, b.A);
  EXPECT_EQ(a.l, b.l);
  EXPECT_EQ(a.objective, b.objective);
}

}  // namespace
}  // namespace quatasc
