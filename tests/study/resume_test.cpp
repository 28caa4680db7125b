// Sweeps that lose nothing: `quatasc-bench compare` killed with SIGKILL at a seeded random
// point and resumed equals the uninterrupted sweep (timings aside); a last row cut short is
// rerun; a child run that segfaults (the fault injector's segfault kind) is retried once,
// then reported as a crash apart from the failed runs; merge refuses shards of different
// sweeps and overlapping shards, naming the files. Tiny sweeps (6 runs of ~1 s).

#include <quatasc/assembly/fault_injection.hpp>
#include <quatasc/assembly/runner.hpp>
#include <quatasc/study/study.hpp>

#include <gtest/gtest.h>

#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <thread>

namespace quatasc::study {
namespace {

namespace fs = std::filesystem;

std::string fresh_dir(const std::string& name) {
  const std::string dir = (fs::path(QUATASC_BINARY_DIR) / "test_runs" / "resume" / name).string();
  fs::remove_all(dir);
  fs::create_directories(fs::path(dir).parent_path());
  return dir;
}

std::string read_text(const fs::path& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// compare.csv's rows without the timing columns (solve times vary from run to run).
std::vector<std::vector<std::string>> without_timings(const Table& t) {
  std::vector<std::vector<std::string>> out;
  for (const auto& row : t.rows) {
    out.emplace_back();
    for (std::size_t i = 0; i < t.header.size(); ++i)
      if (t.header[i].find("_us") == std::string::npos) out.back().push_back(t.header[i] + "=" + row[i]);
  }
  return out;
}

// The CLI's arguments of the tiny sweep: 1 solver x 2 weightings x 1 representation x 3 seeds.
std::vector<std::string> sweep_args(const std::string& out) {
  return {QUATASC_BENCH_PROGRAM,
          "compare",
          "--solvers",
          "active_set",
          "--weightings",
          "identity,paper",
          "--representations",
          "quaternion",
          "--seeds",
          "3",
          "--jobs",
          "2",
          "-q",
          "--out",
          out};
}

pid_t spawn(const std::vector<std::string>& args) {
  const pid_t pid = fork();
  if (pid == 0) {
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    if (!freopen("/dev/null", "w", stdout)) _exit(126);
    execv(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

int run_to_end(const std::vector<std::string>& args) {
  int status = 0;
  waitpid(spawn(args), &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

int complete_rows(const fs::path& rows) {
  const std::string text = read_text(rows);
  int lines = 0;
  for (const char c : text) lines += c == '\n';
  return lines > 0 ? lines - 1 : 0;  // the header
}

// The uninterrupted sweep, in a folder of the test's own (ctest runs each test in its own process, in parallel).
Table uninterrupted(const std::string& name) {
  const std::string dir = fresh_dir(name);
  EXPECT_EQ(run_to_end(sweep_args(dir)), 0);
  return read_csv((fs::path(dir) / "compare.csv").string());
}

TEST(Resume, ASweepKilledAtASeededRandomPointResumesToTheUninterruptedSweep) {
  const Table expected = uninterrupted("killed_expected");
  ASSERT_EQ(expected.rows.size(), 6u);
  const std::string dir = fresh_dir("killed");
  std::mt19937 random(31);  // seeded: the kill lands after 1 … 5 of the 6 rows
  const int kill_after = std::uniform_int_distribution<int>(1, 5)(random);
  const pid_t pid = spawn(sweep_args(dir));
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (complete_rows(fs::path(dir) / "rows.csv") < kill_after && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ASSERT_EQ(kill(pid, SIGKILL), 0);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL);
  const int kept = complete_rows(fs::path(dir) / "rows.csv");
  EXPECT_GE(kept, kill_after);
  EXPECT_FALSE(fs::exists(fs::path(dir) / "compare.csv") && kept < 6);  // no report of a part of the sweep

  ASSERT_EQ(run_to_end({QUATASC_BENCH_PROGRAM, "compare", "--resume", dir, "-q"}), 0);
  EXPECT_EQ(without_timings(read_csv((fs::path(dir) / "compare.csv").string())), without_timings(expected));
  const std::string json = read_text(fs::path(dir) / "compare.json");
  EXPECT_NE(json.find("\"resumed_runs\": " + std::to_string(kept)), std::string::npos) << json.substr(0, 900);
  EXPECT_EQ(complete_rows(fs::path(dir) / "rows.csv"), 6);  // the rerun runs appended, none twice
}

TEST(Resume, ALastRowCutShortIsDetectedAndRerun) {
  const std::string dir = fresh_dir("truncated");
  ASSERT_EQ(run_to_end(sweep_args(dir)), 0);
  const Table expected = read_csv((fs::path(dir) / "compare.csv").string());
  const fs::path rows = fs::path(dir) / "rows.csv";
  const std::string text = read_text(rows);
  const std::size_t last_line = text.rfind('\n', text.size() - 2) + 1;
  fs::resize_file(rows, last_line + (text.size() - last_line) / 2);  // half of the last row: a write cut short
  fs::remove(fs::path(dir) / "compare.csv");
  ASSERT_EQ(complete_rows(rows), 5);

  ASSERT_EQ(run_to_end({QUATASC_BENCH_PROGRAM, "compare", "--resume", dir, "-q"}), 0);
  EXPECT_EQ(without_timings(read_csv((fs::path(dir) / "compare.csv").string())), without_timings(expected));
  const std::string json = read_text(fs::path(dir) / "compare.json");
  EXPECT_NE(json.find("\"truncated_rows\": 1"), std::string::npos);
  EXPECT_NE(json.find("\"resumed_runs\": 5"), std::string::npos);
  EXPECT_EQ(complete_rows(rows), 6);
  EXPECT_EQ(read_csv(rows.string()).rows.size(), 6u);  // the cut row is gone, not left mid-file
}

// The command's output (stdout and stderr) and its exit status.
std::pair<std::string, int> run_command(const std::string& command) {
  FILE* p = popen((command + " 2>&1").c_str(), "r");
  std::string out;
  char buf[512];
  while (fgets(buf, sizeof buf, p)) out += buf;
  const int status = pclose(p);
  return {out, WIFEXITED(status) ? WEXITSTATUS(status) : -1};
}

TEST(Resume, ResumeRefusesOptionsOfAnotherSweep) {
  const std::string dir = fresh_dir("refuse");
  const std::string resume = std::string(QUATASC_BENCH_PROGRAM) + " compare -q --resume " + dir;
  const auto [missing, missing_status] = run_command(resume);  // no sweep.csv there
  EXPECT_NE(missing_status, 0);
  EXPECT_NE(missing.find(dir + "/sweep.csv is missing"), std::string::npos) << missing;

  // A finished sweep of sweep_args()'s options (synthetic rows, every run there): resuming it
  // runs nothing.
  fs::create_directories(dir);
  Sweep sweep = Sweep::standard();
  sweep.solvers = {"active_set"};
  sweep.resolutions = {"identity", "paper"};
  sweep.representations = {"quaternion"};
  sweep.seeds = 3;
  write_sweep_file({sweep, 0, 1, Origin::here().commit}, (fs::path(dir) / "sweep.csv").string());
  {
    RowJournal rows((fs::path(dir) / "rows.csv").string(), 6);
    for (const RunSpec& spec : sweep.grid()) rows.append(failed_run(spec, "timeout in state 'search'", 6));
  }
  const std::string path = dir + "/sweep.csv";
  const std::string rule = "; a resumed sweep is the one its sweep.csv names (give no sweep option, or its own)";
  for (const auto& [options, error] : std::vector<std::pair<std::string, std::string>>{
           {" --seeds 5", "--seeds 5 is not " + path + "'s seeds 3"},
           {" --weightings paper", "--weightings paper is not " + path + "'s resolutions identity,paper"},
           {" --seeds 3 --first-seed 101", "--first-seed 101 is not " + path + "'s first_seed 1"},
           {" --solvers pinv", "--solvers pinv is not " + path + "'s solvers active_set"},
           {" --uncertainty-scale 0.5", "--uncertainty-scale 0.5 is not " + path + "'s uncertainty_scale 1"},
           {" --shard 1/2", "--shard 1/2 is not " + path + "'s shard 0/1"}}) {
    const auto [out, status] = run_command(resume + options);
    EXPECT_NE(status, 0) << options;
    EXPECT_NE(out.find("--resume " + dir + ": " + error + rule), std::string::npos) << options << ": " << out;
  }
  // The sweep's own options with --resume: accepted, and nothing runs again.
  const auto [same, same_status] =
      run_command(resume + " --solvers active_set --weightings identity,paper --representations quaternion --seeds 3");
  EXPECT_EQ(same_status, 0) << same;
  EXPECT_NE(same.find("resumed: 6 runs from rows.csv, 0 run now"), std::string::npos) << same;
}

// A runner like run_one whose seed-2 run segfaults on every try and whose seed-1 run
// segfaults on its first try only (the child counts its tries in a file).
// What the segfault injector's crash reads as: the signal, or, under AddressSanitizer, ASan's
// handler of it, which reports and exits with status 1 (either way a crash, not a failed run).
#if defined(__SANITIZE_ADDRESS__)
const std::string kSegfaultCrash = "exit status 1";
#else
const std::string kSegfaultCrash = "signal 11 (SIGSEGV)";
#endif

RunFunction crashing_runner(const std::string& tries_dir) {
  return [tries_dir](const Sweep& sweep, const RunSpec& spec) {
    const fs::path tries = fs::path(tries_dir) / ("seed_" + std::to_string(spec.seed));
    const int before = static_cast<int>(read_text(tries).size());
    std::ofstream(tries, std::ios::app) << 'x';
    assembly::RunOptions run;
    run.task_file = sweep.task_file;
    run.solver = spec.solver;
    run.weighting = spec.resolution;
    run.representation = spec.representation;
    run.seed = spec.seed;
    run.draw_uncertainty = true;
    run.out_dir = "";
    run.write_log = false;
    run.write_plots = false;
    run.max_time = 1.0;  // short runs: the crash is at 0.2 s
    if (spec.seed == 2 || (spec.seed == 1 && before == 0))
      run.faults.push_back(assembly::parse_fault_spec("segfault@0.2"));
    return assembly::run_assembly(run);
  };
}

TEST(Resume, AChildThatSegfaultsIsRetriedOnceThenReportedAsACrash) {
  const std::string dir = fresh_dir("crash");
  fs::create_directories(dir);
  Sweep sweep = Sweep::standard();
  sweep.solvers = {"active_set"};
  sweep.resolutions = {"paper"};
  sweep.representations = {"quaternion"};
  sweep.seeds = 3;
  RunPolicy policy;
  policy.execution = Execution::kProcesses;
  policy.jobs = 2;
  policy.rows_file = (fs::path(dir) / "rows.csv").string();
  const Results r = run(sweep, policy, crashing_runner(dir));
  ASSERT_EQ(r.runs.size(), 3u);
  EXPECT_EQ(read_text(fs::path(dir) / "seed_1"), "xx");  // crashed once, retried, ran
  EXPECT_EQ(read_text(fs::path(dir) / "seed_2"), "xx");  // crashed on its try and its one retry
  EXPECT_EQ(read_text(fs::path(dir) / "seed_3"), "x");
  EXPECT_FALSE(r.runs[0].crashed);
  EXPECT_EQ(r.runs[0].reason, "stopped at max_time in state 'go_to_start'");
  EXPECT_NEAR(r.runs[0].metric("cycle_time_s"), 1.0, 0.01);  // it ran to max_time [s]
  EXPECT_FALSE(r.runs[2].crashed);
  const study::Run& crash = r.runs[1];
  EXPECT_TRUE(crash.crashed);
  EXPECT_EQ(crash.seed, 2u);
  EXPECT_EQ(crash.reason, "crashed (" + kSegfaultCrash + ") on 2 tries");
  ASSERT_EQ(r.cells.size(), 1u);
  EXPECT_EQ(r.cells[0].runs, 2);     // the crash is not a run with a result
  EXPECT_EQ(r.cells[0].crashes, 1);  // but counted apart
  EXPECT_EQ(r.cells[0].failures.find("crashed"), std::string::npos) << r.cells[0].failures;
  EXPECT_EQ(complete_rows(policy.rows_file), 3);  // the crash has its row too: a resume does not rerun it

  write_report(r, dir);
  const std::string md = read_text(fs::path(dir) / "compare.md");
  EXPECT_NE(md.find("2 runs, 1 crashed (see Crashes)"), std::string::npos);
  EXPECT_NE(md.find("| active_set | paper | quaternion | 2 | crashed (" + kSegfaultCrash + ") on 2 tries |"),
            std::string::npos)
      << md;
  const std::string json = read_text(fs::path(dir) / "compare.json");
  EXPECT_NE(json.find("\"crashes\": 1,"), std::string::npos);
  EXPECT_NE(json.find("\"runs\": 2, \"crashes\": 1"), std::string::npos);
  // Read back (a merge), the crash stays a crash.
  const std::vector<study::Run> back = runs_of_table(read_csv((fs::path(dir) / "compare.csv").string()));
  EXPECT_TRUE(back[1].crashed);
  EXPECT_FALSE(back[0].crashed);
}

// A shard folder of synthetic runs (no simulation): compare.csv and sweep.csv.
void write_shard(const fs::path& dir, int index, int count, const std::string& solvers = "active_set",
                 const std::string& commit = "abc", std::size_t drop_last_runs = 0) {
  fs::create_directories(dir);
  Sweep sweep = Sweep::standard();
  sweep.solvers = {solvers};
  sweep.resolutions = {"paper"};
  sweep.representations = {"quaternion"};
  sweep.seeds = 4;
  std::vector<Run> runs;
  for (const RunSpec& spec : sweep.grid())
    if (spec.index % count == index) runs.push_back(failed_run(spec, "timeout in state 'search'", 6));
  runs.resize(runs.size() - drop_last_runs);
  write_csv(runs_table(runs, 6), (dir / "compare.csv").string());
  write_sweep_file({sweep, index, count, commit}, (dir / "sweep.csv").string());
}

std::string merge_error(const std::vector<std::string>& dirs, const std::string& out,
                        const MergeOptions& options = {}) {
  try {
    merge_directories(dirs, out, options);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "merged";
}

TEST(Resume, MergeRefusesShardsOfDifferentSweepsAndOverlappingShards) {
  const fs::path root = fresh_dir("merge");
  write_shard(root / "a0", 0, 2);
  write_shard(root / "a1", 1, 2);
  write_shard(root / "other_solver", 1, 2, "pinv");
  write_shard(root / "other_commit", 1, 2, "active_set", "def");
  write_shard(root / "a1_again", 1, 2);
  write_shard(root / "all", 0, 1);
  const auto d = [&root](const char* name) { return (root / name).string(); };
  EXPECT_EQ(merge_error({d("a0"), d("a1")}, d("out")), "merged");
  EXPECT_EQ(merge_error({d("a0"), d("other_solver")}, d("out")),
            "merge: " + d("a0") + "/sweep.csv and " + d("other_solver") +
                "/sweep.csv are of different sweeps (solvers: 'active_set' vs 'pinv')");
  EXPECT_EQ(merge_error({d("a0"), d("other_commit")}, d("out")),
            "merge: " + d("a0") + "/sweep.csv and " + d("other_commit") +
                "/sweep.csv are of different sweeps (commit: 'abc' vs 'def')");
  EXPECT_EQ(merge_error({d("a0"), d("a1"), d("a1_again")}, d("out")),
            "merge: " + d("a1") + "/compare.csv and " + d("a1_again") +
                "/compare.csv overlap: both hold active_set / paper / quaternion, seed 2, uncertainty scale 1");
  EXPECT_NE(merge_error({d("all"), d("a1")}, d("out")).find("overlap"), std::string::npos);
  fs::remove(root / "a1" / "sweep.csv");
  EXPECT_EQ(merge_error({d("a0"), d("a1")}, d("out")),
            "merge: " + d("a1") + "/sweep.csv is missing (" + d("a0") +
                "/sweep.csv is there): these folders are not shards of one sweep");
}

TEST(Resume, MergeRefusesAnIncompleteSetOfShardsNamingWhatIsMissingUnlessAllowedPartial) {
  const fs::path root = fresh_dir("merge_incomplete");
  // 4 seeds in 4 shards: one run each; b1 is short of its one run, shard 2/4 is not given.
  write_shard(root / "b0", 0, 4);
  write_shard(root / "b1", 1, 4, "active_set", "abc", 1);
  write_shard(root / "b3", 3, 4);
  const auto d = [&root](const char* name) { return (root / name).string(); };
  const std::string missing = d("b1") +
                              "/compare.csv holds 0 of shard 1/4's 1 run, without active_set / paper / quaternion, "
                              "seed 2; shard 2/4 of seeds 1-4 (1 run) is not given";
  EXPECT_EQ(merge_error({d("b0"), d("b1"), d("b3")}, d("out")),
            "merge: the shards are not the whole sweep: " + missing +
                " (merge with --allow-partial, MergeOptions::allow_partial, to report what there is)");
  EXPECT_FALSE(fs::exists(root / "out" / "compare.csv"));  // nothing merged

  MergeOptions partial;
  partial.allow_partial = true;
  EXPECT_EQ(merge_error({d("b0"), d("b1"), d("b3")}, d("out"), partial), "merged");
  const Results r = merge_directories({d("b0"), d("b1"), d("b3")}, d("out"), partial);
  EXPECT_EQ(r.runs.size(), 2u);
  EXPECT_EQ(r.missing, missing);
  EXPECT_NE(read_text(root / "out" / "compare.md").find("A partial merge (merge --allow-partial)"), std::string::npos);
  EXPECT_NE(read_text(root / "out" / "compare.json").find("\"missing\": \"" + missing + "\""), std::string::npos);

  // A row that is no run of its shard (a compare.csv of shard 0/4 filed as shard 1/4's).
  write_shard(root / "b2", 2, 4);
  fs::copy_file(root / "b0" / "compare.csv", root / "b1" / "compare.csv", fs::copy_options::overwrite_existing);
  EXPECT_EQ(merge_error({d("b1"), d("b2"), d("b3")}, d("out"), partial),
            "merge: " + d("b1") + "/compare.csv: run 0 (active_set / paper / quaternion, seed 1) is not a run of " +
                "shard 1/4 of " + d("b1") + "/sweep.csv");

  // The program: refuses (non-zero, the missing shard named), or warns with --allow-partial.
  fs::remove_all(root / "out");
  const std::string merge =
      std::string(QUATASC_BENCH_PROGRAM) + " merge " + d("b0") + " " + d("b3") + " --out " + d("out");
  const auto [refused, refused_status] = run_command(merge);
  EXPECT_NE(refused_status, 0);
  EXPECT_NE(refused.find("shard 1/4 of seeds 1-4 (1 run) is not given; shard 2/4 of seeds 1-4 (1 run) is not given"),
            std::string::npos)
      << refused;
  EXPECT_FALSE(fs::exists(root / "out" / "compare.csv"));
  const auto [warned, warned_status] = run_command(merge + " --allow-partial");
  EXPECT_EQ(warned_status, 0) << warned;
  EXPECT_NE(warned.find("merge: warning: a partial merge, not the whole sweep: shard 1/4"), std::string::npos)
      << warned;
  EXPECT_TRUE(fs::exists(root / "out" / "compare.csv"));

  // A shard that did not finish (rows.csv, no compare.csv): named, with the way to finish it.
  fs::remove(root / "b3" / "compare.csv");
  std::ofstream(root / "b3" / "rows.csv") << "run_index\n";
  EXPECT_EQ(merge_error({d("b0"), d("b3")}, d("out"), partial),
            "merge: " + d("b3") + "/compare.csv is missing: the sweep in " + d("b3") +
                " did not finish (finish it with `quatasc-bench compare --resume " + d("b3") + "`)");
}

// A run without simulation: an inserted run of the spec's cell, at once.
assembly::RunSummary instant_run(const Sweep&, const RunSpec& spec) {
  assembly::RunSummary s;
  s.solver = spec.solver;
  s.weighting = spec.resolution;
  s.representation = spec.representation;
  s.seed = spec.seed;
  s.success = true;
  s.reason = "inserted";
  return s;
}

// While alive, files of this process (and its children) cannot grow past `bytes` (root is no
// exception: chmod would not stop it): a write beyond fails with EFBIG, "File too large".
class FileSizeLimit {
 public:
  explicit FileSizeLimit(rlim_t bytes) {
    getrlimit(RLIMIT_FSIZE, &before_);
    signal(SIGXFSZ, SIG_IGN);  // else the write past the limit kills the process
    rlimit limit = before_;
    limit.rlim_cur = bytes;
    setrlimit(RLIMIT_FSIZE, &limit);
  }
  ~FileSizeLimit() {
    setrlimit(RLIMIT_FSIZE, &before_);
    signal(SIGXFSZ, SIG_DFL);
  }

 private:
  rlimit before_{};
};

TEST(Resume, ARowsFileThatCannotBeWrittenStopsTheSweepWithAnErrorNamingIt) {
  Sweep sweep = Sweep::standard();
  sweep.solvers = {"active_set"};
  sweep.resolutions = {"paper"};
  sweep.representations = {"quaternion"};
  sweep.seeds = 8;
  const RunSpec first = sweep.grid().front();
  const std::size_t header = csv_line(csv_header(6)).size();
  const std::size_t row = csv_line(csv_row(make_run(first, instant_run(sweep, first), 6), 6)).size();
  for (const Execution execution : {Execution::kThreads, Execution::kProcesses}) {
    const bool threads = execution == Execution::kThreads;
    const std::string dir = fresh_dir(threads ? "unwritable_threads" : "unwritable_processes");
    fs::create_directories(dir);
    RunPolicy policy;
    policy.execution = execution;
    policy.jobs = 2;
    policy.rows_file = (fs::path(dir) / "rows.csv").string();
    std::string error = "(the sweep ran to its end)";
    {
      // Room for the header and two rows (a child's own row file is one): the third fails.
      const FileSizeLimit limit(header + 2 * row + row / 2);
      try {
        run(sweep, policy, instant_run);  // before the fix: std::terminate from a worker thread
      } catch (const std::runtime_error& e) {
        error = e.what();
      }
    }
    EXPECT_EQ(error, policy.rows_file +
                         ": write failed (File too large); the sweep stopped with 2 of its 8 runs "
                         "recorded there")
        << (threads ? "threads" : "processes");
    EXPECT_EQ(complete_rows(policy.rows_file), 2);
  }
}

TEST(Resume, TheRowsFileKeepsCompleteRowsAndDropsACutOne) {
  const fs::path dir = fresh_dir("journal");
  fs::create_directories(dir);
  const std::string path = (dir / "rows.csv").string();
  Sweep sweep = Sweep::standard();
  sweep.solvers = {"active_set"};
  sweep.resolutions = {"paper"};
  sweep.representations = {"quaternion"};
  sweep.seeds = 2;
  const std::vector<RunSpec> grid = sweep.grid();
  {
    RowJournal journal(path, 6);
    journal.append(failed_run(grid[0], "timeout in state 'align', with \"quotes\"", 6));
    journal.append(failed_run(grid[1], "error: x", 6));
  }
  JournalRows rows = read_journal(path, 6);
  ASSERT_EQ(rows.runs.size(), 2u);
  EXPECT_EQ(rows.truncated, 0);
  EXPECT_EQ(rows.runs[0].reason, "timeout in state 'align', with \"quotes\"");
  std::ofstream(path, std::ios::app) << "2,active_set,pa";  // a write cut short
  rows = read_journal(path, 6);
  EXPECT_EQ(rows.runs.size(), 2u);
  EXPECT_EQ(rows.truncated, 1);
  EXPECT_EQ(read_text(path).back(), '\n');                  // cut back to the last complete row
  EXPECT_THROW(read_journal(path, 7), std::runtime_error);  // another robot's header
}

}  // namespace
}  // namespace quatasc::study
