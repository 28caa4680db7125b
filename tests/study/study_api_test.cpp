// The study API (quatasc/study/study.hpp): Sweep::validate()'s messages name the field and
// the valid choices; the thread policy gives the runs the process policy gives; and a study
// run from the library writes the compare.json (timings aside) that `quatasc-bench compare`
// writes for the same axes and seeds (4 simulated runs each way).

#include <quatasc/assembly/runner.hpp>
#include <quatasc/solvers/registry/registry.hpp>
#include <quatasc/study/study.hpp>

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

namespace quatasc::study {
namespace {

namespace fs = std::filesystem;

std::string message_of(const Sweep& s) {
  try {
    s.validate();
  } catch (const FieldError& e) {
    return e.what();
  }
  return "(no error)";
}

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

TEST(StudyApi, ValidateNamesTheFieldAndTheValidChoices) {
  const Sweep standard = Sweep::standard();
  EXPECT_NO_THROW(standard.validate());
  EXPECT_EQ(standard.task_file, assembly::default_task_file());
  Sweep s = standard;
  s.solvers = {"active_set", "simplex"};
  EXPECT_EQ(message_of(s),
            "solvers: unknown value 'simplex'; valid values are [" + joined(quatasc::solvers::backend_names()) + "]");
  s = standard;
  s.resolutions = {"heavy"};
  EXPECT_EQ(message_of(s),
            "resolutions: unknown value 'heavy'; valid values are [identity, paper, inertia, velocity, joint_limits, "
            "manipulability, posture, kinetic_energy]");
  s = standard;
  s.representations = {"zzy"};
  EXPECT_EQ(message_of(s), "representations: unknown value 'zzy'; valid values are [" +
                               joined(valid_names(NameKind::kRepresentation)) + "]");
  s.representations = {};
  EXPECT_EQ(message_of(s), "representations: empty list");
  s.representations = {"quaternion", "QUATERNION"};
  EXPECT_EQ(message_of(s), "representations: 'QUATERNION' is listed twice");
  s = standard;
  s.seeds = 0;
  EXPECT_EQ(message_of(s), "seeds: expected 1..100000, got 0");
  s.seeds = 2;
  s.first_seed = ~std::uint64_t{0};
  EXPECT_EQ(message_of(s), "first_seed: the last seed 18446744073709551615 + 2 - 1 exceeds 2^64 - 1");
  s = standard;
  s.uncertainty_scale = -0.5;
  EXPECT_EQ(message_of(s), "uncertainty_scale: expected a finite value >= 0");
  s.uncertainty_scale = std::nan("");
  EXPECT_EQ(message_of(s), "uncertainty_scale: expected a finite value >= 0");
  s = standard;
  s.task_file.clear();
  EXPECT_EQ(message_of(s), "task_file: empty; give a task file (YAML)");
  s = standard;
  s.solvers = {"pinv"};
  s.resolutions = {"posture"};
  EXPECT_EQ(message_of(s),
            "resolutions: no runnable cell: a redundancy criterion needs a backend with inequalities (not pinv)");
  // A FieldError is a std::invalid_argument, and the policy's fields are checked alike.
  RunPolicy p;
  p.jobs = -1;
  EXPECT_THROW(p.validate(), std::invalid_argument);
  p.jobs = 2;
  p.shard_index = 2;
  p.shard_count = 2;
  try {
    p.validate();
    FAIL() << "accepted";
  } catch (const FieldError& e) {
    EXPECT_EQ(e.field(), "shard");
    EXPECT_EQ(std::string(e.what()), "shard: expected 0 <= I < N, got '2/2'");
  }
}

// The sweep of both comparisons: one solver, two resolutions, two draws.
Sweep small() {
  Sweep s = Sweep::standard();
  s.solvers = {"active_set"};
  s.resolutions = {"paper", "inertia"};
  s.representations = {"quaternion"};
  s.seeds = 2;
  s.first_seed = 1001;
  return s;
}

std::string read_text(const fs::path& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// compare.json without its provenance line and its timings (the only fields that differ
// between two runs of one sweep).
std::string without_timings(const std::string& json) {
  static const std::regex timing(R"re("(step|solve)_time_us_[a-z0-9]+": [^,}]+(, )?)re");
  // The provenance line and the origin (date, command line) say where and when, not what.
  static const std::regex provenance(R"re(  "(provenance|origin)": [^\n]*\n)re");
  return std::regex_replace(std::regex_replace(json, provenance, ""), timing, "");
}

std::string json_of(const Results& r) {
  std::ostringstream o;
  write_json(o, r);
  return o.str();
}

TEST(StudyApi, ThreadsAndProcessesGiveTheSameRuns) {
  RunPolicy threads;
  threads.jobs = 2;
  RunPolicy processes = threads;
  processes.execution = Execution::kProcesses;
  const Results a = run(small(), threads), b = run(small(), processes);
  ASSERT_EQ(a.runs.size(), 4u);
  ASSERT_EQ(b.runs.size(), 4u);
  for (std::size_t i = 0; i < a.runs.size(); ++i) EXPECT_TRUE(a.runs[i].success) << a.runs[i].reason;
  EXPECT_EQ(without_timings(json_of(a)), without_timings(json_of(b)));
  // Not vacuous: the two resolutions' runs differ, and a timing is stripped.
  EXPECT_NE(a.runs[0].metric("kinetic_energy_J"), a.runs[2].metric("kinetic_energy_J"));
  EXPECT_NE(without_timings(json_of(a)).size(), json_of(a).size());
}

TEST(StudyApi, TheLibraryWritesTheProgramsCompareJson) {
  const fs::path root = fs::path(QUATASC_BINARY_DIR) / "test_runs";
  const fs::path lib_dir = root / "study_api_library", cli_dir = root / "study_api_program";
  fs::remove_all(lib_dir);
  fs::remove_all(cli_dir);
  RunPolicy policy;
  policy.jobs = 2;
  const Results r = run(small(), policy);
  write_report(r, lib_dir.string());
  const std::string command = std::string(QUATASC_BENCH_PROGRAM) +
                              " compare --solvers active_set --weightings paper,inertia --representations quaternion "
                              "--seeds 2 --first-seed 1001 --jobs 2 -q --out " +
                              cli_dir.string() + " > /dev/null";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  const std::string lib = read_text(lib_dir / "compare.json"), cli = read_text(cli_dir / "compare.json");
  ASSERT_FALSE(lib.empty());
  EXPECT_EQ(without_timings(lib), without_timings(cli));
  EXPECT_NE(lib.find("\"metric\": \"kinetic_energy_J\""), std::string::npos);  // the paired list is there
  EXPECT_TRUE(fs::exists(lib_dir / "compare.md"));
  EXPECT_TRUE(fs::exists(lib_dir / "compare.csv"));
  // The cells' medians, as the API promises them.
  ASSERT_EQ(r.cells.size(), 2u);
  EXPECT_EQ(r.cells[0].resolution, "paper");
  EXPECT_EQ(r.cells[0].runs, 2);
  EXPECT_GT(r.cells[0].metric("cycle_time_s"), 10.0);
  EXPECT_LT(r.cells[0].metric("cycle_time_s"), 40.0);
}

}  // namespace
}  // namespace quatasc::study
