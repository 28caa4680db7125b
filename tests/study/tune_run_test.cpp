// One tiny real tune of the shipped task through quatasc-bench's library path (run_tune):
// two parameters, two tuning draws, one confirmation draw. It checks what a tune writes and
// that a second tune in the same folder replays the cache without one run.

#include <quatasc/study/task_values.hpp>
#include <quatasc/study/tune_assembly.hpp>
#include <quatasc/study/tuning_file.hpp>

#include <quatasc/assembly/task_file.hpp>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace quatasc::study {
namespace {

namespace fs = std::filesystem;

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(TuneRun, ATinyRealTuneWritesItsTaskAndReportAndResumes) {
  const fs::path dir = fs::temp_directory_path() / "quatasc_tune_run_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string task = std::string(QUATASC_TEST_DATA_DIR) + "/tasks/estop_insertion.yaml";
  const std::string text = "version: 1\ntask: " + task +
                           "\n"
                           "parameters:\n"
                           "  - {key: states.release.outputs.z.velocity, min: 0.01, max: 0.08, scale: log}\n"
                           "  - {key: states.centre.guards.0.when.any.1.time_in_state.at_least, min: 1.0, max: 3.0}\n"
                           "seeds: {tuning: {first: 8001, count: 2}, confirmation: {first: 9001, count: 1}}\n"
                           "optimizer: {method: subplex, max_evaluations: 4, initial_step: 0.5}\n";
  const TuningFile file = parse_tuning_file(text, (dir / "tiny.yaml").string(), dir.string());
  TuneRunOptions options;
  options.out_dir = (dir / "out").string();
  options.jobs = 2;
  options.progress = false;
  const TuneReport r = run_tune(file, options);

  EXPECT_EQ(r.result.history.size(), 5u);  // the start and four local points
  // The first local point is the start again (through the unit cube): run once.
  EXPECT_TRUE(r.result.history[1].from_cache);
  EXPECT_EQ(r.result.computed, 4);
  ASSERT_EQ(r.result.start.runs.size(), 2u);
  // The shipped task inserts the two draws at its own values, in its 18 s (Figs. 5-7).
  EXPECT_EQ(r.result.start.score.successes, 2);
  EXPECT_GT(r.result.start.score.cycle_time_median_s, 15.0);
  EXPECT_LT(r.result.start.score.cycle_time_median_s, 21.0);
  // A faster retreat and a shorter centring can only shorten the cycle: the tune found one.
  EXPECT_TRUE(r.result.best.score.feasible) << r.result.best.score.violation;
  EXPECT_LT(r.result.best.score.objective, r.result.start.score.objective - 0.5);

  // The tuned task: the header says how it was made; it loads (from its own folder, its
  // file names rewritten) and holds the best values.
  const std::string tuned = read(r.tuned_task_path);
  EXPECT_NE(tuned.find("# Tuned by quatasc"), std::string::npos);
  // ... which build made it (a commit, or the words for a build outside a git checkout).
  EXPECT_NE(tuned.find("(quatasc-bench tune, build commit "), std::string::npos);
  EXPECT_EQ(tuned.find("build commit )"), std::string::npos);
  EXPECT_NE(tuned.find("tuning seeds 8001-8002, confirmation seeds 9001-9001"), std::string::npos);
  EXPECT_NO_THROW(assembly::load_task_file(r.tuned_task_path));
  EXPECT_EQ(find_task_value(tuned, "states.release.outputs.z.velocity").value, r.result.best.values[0]);
  // The retreat's comment was written for 20 mm/s: once tuned, it says so.
  const bool retreat_tuned = r.result.best.values[0] != 0.02;
  EXPECT_EQ(tuned.find("# (tuned: velocity from 0.02) [m/s] 20 mm/s up") != std::string::npos, retreat_tuned);
  EXPECT_EQ(tuned.find("# [m/s] 20 mm/s up") != std::string::npos, !retreat_tuned);

  // The report names both seed ranges and holds the confirmation.
  ASSERT_TRUE(r.confirmed);
  EXPECT_EQ(r.confirmation.untuned.size(), 1u);
  EXPECT_EQ(r.confirmation.tuned.size(), 1u);
  const std::string md = read(fs::path(options.out_dir) / "tune.md");
  EXPECT_NE(md.find("Tuning seeds 8001-8002; confirmation seeds 9001-9001"), std::string::npos);
  EXPECT_NE(md.find("never used for tuning"), std::string::npos);
  EXPECT_TRUE(fs::exists(fs::path(options.out_dir) / "tune_convergence.png"));
  EXPECT_NE(read(fs::path(options.out_dir) / "tune.json").find("\"confirmation\""), std::string::npos);

  // Again in the same folder: every point from the cache, the same answer.
  options.confirm = false;
  options.write_plot = false;
  const TuneReport again = run_tune(file, options);
  EXPECT_EQ(again.result.computed, 0);
  EXPECT_EQ(again.result.best.values, r.result.best.values);

  // A cache cut by a kill in its last line: that point is computed again, nothing else.
  const fs::path cache = fs::path(options.out_dir) / "tune_cache.tsv";
  std::string lines = read(cache);
  lines.resize(lines.size() - 5);
  std::ofstream(cache, std::ios::trunc) << lines;
  const TuneReport cut = run_tune(file, options);
  EXPECT_EQ(cut.result.computed, 1);
  EXPECT_EQ(cut.result.best.values, r.result.best.values);

  // Another problem's cache is refused, not replayed.
  const TuningFile other = parse_tuning_file(std::string(text).replace(text.find("count: 2"), 8, "count: 3"),
                                             (dir / "tiny.yaml").string(), dir.string());
  EXPECT_THROW(run_tune(other, options), std::runtime_error);
  fs::remove_all(dir);
}

TEST(TuneRun, ASetWithTuningSeedsOfItsOwnRunsOnThemAndTheConfirmationOnTheFilesOwn) {
  const std::string task = std::string(QUATASC_TEST_DATA_DIR) + "/tasks/estop_insertion.yaml";
  const std::string text =
      "version: 1\ntask: " + task +
      "\n"
      "runs: [{weighting: paper}, {weighting: paper, uncertainty_scale: 2, tuning_seeds: {first: 3001, count: 2}}]\n"
      "parameters:\n"
      "  - {key: states.release.outputs.z.velocity, min: 0.01, max: 0.08, scale: log}\n"
      "seeds: {tuning: {first: 8001, count: 1}, confirmation: {first: 9001, count: 1}}\n";
  const TuningFile file = parse_tuning_file(text, "tiny.yaml", ".");
  const std::vector<RunOutcome> tuning = run_task_text_on_tuning_seeds(file, file.task_text, 2);
  ASSERT_EQ(tuning.size(), 3u);
  EXPECT_EQ(tuning[0].seed, 8001u);
  EXPECT_EQ(tuning[1].seed, 3001u);
  EXPECT_EQ(tuning[2].seed, 3002u);
  for (const RunOutcome& o : tuning) {
    EXPECT_TRUE(o.success) << o.seed << ": " << o.reason;
    EXPECT_GT(o.cycle_time_s, 15.0);  // the paper's task: 18 s
    EXPECT_LT(o.peak_force_N, 40.0);
  }
  // The confirmation runs every set on the file's confirmation seeds.
  const std::vector<RunOutcome> confirmation = run_task_text(file, file.task_text, file.confirmation_seeds, 2);
  ASSERT_EQ(confirmation.size(), 2u);
  EXPECT_EQ(confirmation[0].seed, 9001u);
  EXPECT_EQ(confirmation[1].seed, 9001u);
}

TEST(TuneRun, ARunThatCannotStartStopsTheTuneWithItsMessage) {
  const std::string task = std::string(QUATASC_TEST_DATA_DIR) + "/tasks/estop_insertion.yaml";
  const std::string text = "version: 1\ntask: " + task +
                           "\n"
                           "parameters:\n"
                           "  - {key: states.release.outputs.z.velocity, min: 0.01, max: 0.08, scale: log}\n"
                           "seeds: {tuning: {first: 8001, count: 1}, confirmation: {first: 9001, count: 1}}\n";
  const TuningFile file = parse_tuning_file(text, "tiny.yaml", ".");
  // A task refused as it loads (a gain of 0) stops the evaluation with the task file's message.
  try {
    run_task_text(file, replace_task_values(file.task_text, {{"gains.z.force", 0.0}}), file.tuning_seeds, 1);
    FAIL() << "a refused task ran";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("gains.z.force: must be positive, got 0"), std::string::npos) << e.what();
  }
  // A task that loads but whose run cannot start (its scene file is a task file) stops it too,
  // with the run's message: it is not scored as a failed insertion.
  try {
    run_task_text(file, replace_task_words(file.task_text, {{"scene", "estop_insertion.yaml"}}), file.tuning_seeds, 1);
    FAIL() << "a run that cannot start was scored";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(
                  "tune: seed 8001 (active_set, paper, quaternion, uncertainty scale 1) did not run: "),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace quatasc::study
