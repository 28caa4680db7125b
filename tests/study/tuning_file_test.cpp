// The tuning file: the shipped one loads; every error names the file, the line and the
// field, for each kind of mistake a user can make. The tune cache's fingerprint follows the
// robot and scene files the task names.

#include <quatasc/study/task_values.hpp>
#include <quatasc/study/tune_assembly.hpp>
#include <quatasc/study/tuning_file.hpp>

#include <quatasc/assembly/task_file.hpp>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>

namespace quatasc::study {
namespace {

namespace fs = std::filesystem;

const std::string kTask = std::string(QUATASC_TEST_DATA_DIR) + "/tasks/estop_insertion.yaml";

// A valid tuning file of the shipped task; each test breaks one line of it.
std::string valid_text() {
  return "version: 1\n"  // 1
         "task: " +
         kTask +
         "\n"                                                                      // 2
         "runs: {solver: active_set, weighting: paper}\n"                          // 3
         "parameters:\n"                                                           // 4
         "  - {key: states.search.outputs.z.velocity, min: -0.03, max: -0.005}\n"  // 5
         "  - {key: gains.z.force, min: 2.0e-4, max: 2.0e-3, scale: log}\n"        // 6
         "constraints: {min_success_rate: 0.99, max_peak_force_N: 30}\n"           // 7
         "seeds:\n"                                                                // 8
         "  tuning: {first: 2001, count: 4}\n"                                     // 9
         "  confirmation: {first: 7001, count: 10}\n"                              // 10
         "optimizer: {method: subplex, max_evaluations: 20}\n";                    // 11
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

std::string error_of(const std::string& text) {
  try {
    parse_tuning_file(text, "t.yaml", ".");
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(TuningFile, TheValidFileLoadsWithTheTasksOwnValues) {
  const TuningFile f = parse_tuning_file(valid_text(), "t.yaml", ".");
  ASSERT_EQ(f.parameters.size(), 2u);
  EXPECT_EQ(f.parameters[1].scale, ParameterScale::kLog);
  EXPECT_DOUBLE_EQ(f.start[0], -0.01);
  EXPECT_DOUBLE_EQ(f.start[1], 5.0e-4);
  EXPECT_EQ(f.parameter_lines[0], 5);
  EXPECT_EQ(f.tuning_seeds.first, 2001u);
  EXPECT_EQ(f.confirmation_seeds.last(), 7010u);
  EXPECT_EQ(f.optimizer.max_evaluations, 20);
}

TEST(TuningFile, TheShippedTuningFileLoads) {
  const TuningFile f = load_tuning_file(std::string(QUATASC_TEST_DATA_DIR) + "/tuning/estop_fast.yaml");
  EXPECT_GE(f.parameters.size(), 4u);
  EXPECT_FALSE(f.parameters[0].tied.empty());
  EXPECT_FALSE(f.tuning_seeds.overlaps(f.confirmation_seeds));
  EXPECT_EQ(f.confirmation_seeds.count, 500);
  EXPECT_EQ(fs::path(f.task_file).filename(), "estop_insertion.yaml");
}

TEST(TuningFile, EveryShippedTuningFileLoadsWithDisjointSeeds) {
  // data/tuning/: stage 1 and 2 of the fast task, and the Panda's; data/reference/
  // tuning_methods/: the three files of the method comparison.
  for (const std::string dir : {"/tuning", "/reference/tuning_methods"}) {
    int files = 0;
    for (const auto& entry : fs::directory_iterator(std::string(QUATASC_TEST_DATA_DIR) + dir)) {
      if (entry.path().extension() != ".yaml") continue;
      SCOPED_TRACE(entry.path().string());
      const TuningFile f = load_tuning_file(entry.path().string());
      EXPECT_FALSE(f.runs.empty());
      EXPECT_FALSE(f.tuning_seeds.overlaps(f.confirmation_seeds));
      for (const TuningRuns& set : f.runs) EXPECT_FALSE(tuning_seeds_of(f, set).overlaps(f.confirmation_seeds));
      ++files;
    }
    EXPECT_GE(files, 3) << dir;
  }
}

struct BadCase {
  const char* name;
  std::string from, to;
  std::string expected;  // a part of the message, after "t.yaml:<line>: key '<field>'"
};

class TuningFileErrors : public ::testing::TestWithParam<BadCase> {};

TEST_P(TuningFileErrors, NameFileLineAndField) {
  const BadCase& c = GetParam();
  const std::string message = error_of(replaced(valid_text(), c.from, c.to));
  EXPECT_NE(message.find(c.expected), std::string::npos) << message;
  EXPECT_EQ(message.rfind("t.yaml:", 0), 0u) << message;
}

INSTANTIATE_TEST_SUITE_P(
    Each, TuningFileErrors,
    ::testing::Values(
        BadCase{"UnknownKeyPath", "states.search.outputs.z.velocity", "states.serch.outputs.z.velocity",
                "t.yaml:5: key 'parameters.0.key': not a number of the task file"},
        BadCase{"KeyPathOfAWord", "states.search.outputs.z.velocity", "states.search.outputs.z.mode",
                "t.yaml:5: key 'parameters.0.key'"},
        BadCase{"RangeTheTaskRefuses", "min: 2.0e-4, max: 2.0e-3, scale: log", "min: 2.0e-4, max: 2.0e7, scale: log",
                "t.yaml:6: key 'parameters.1.max': the task file refuses 2e+07 for 'gains.z.force'"},
        BadCase{"StartOutsideTheRange", "min: -0.03, max: -0.005", "min: -0.03, max: -0.02",
                "t.yaml:5: key 'parameters.0.min': the task's own value -0.01"},
        BadCase{"MinNotBelowMax", "min: -0.03, max: -0.005", "min: -0.005, max: -0.03",
                "t.yaml:5: key 'parameters.0.max': the range needs min < max"},
        BadCase{"LogScaleOfANegativeRange", "max: -0.005}", "max: -0.005, scale: log}",
                "t.yaml:5: key 'parameters.0.min': a log scale needs min > 0"},
        BadCase{"UnknownScale", "scale: log", "scale: exp", "t.yaml:6: key 'parameters.1.scale': unknown scale 'exp'"},
        BadCase{"OverlappingSeeds", "{first: 7001, count: 10}", "{first: 2003, count: 10}",
                "t.yaml:10: key 'seeds.confirmation': seeds 2003-2012 overlap the tuning seeds 2001-2004"},
        BadCase{"UnknownKey", "optimizer: {method", "optimiser: {method", "t.yaml:11: key 'optimiser': unknown key"},
        BadCase{"UnknownMethod", "method: subplex", "method: simplex",
                "t.yaml:11: key 'optimizer.method': unknown tuning method 'simplex'"},
        BadCase{"NotANumber", "max_peak_force_N: 30", "max_peak_force_N: thirty",
                "t.yaml:7: key 'constraints.max_peak_force_N': expected a force"},
        BadCase{"RateOutOfRange", "min_success_rate: 0.99", "min_success_rate: 99",
                "t.yaml:7: key 'constraints.min_success_rate': must be in [0, 1]"},
        BadCase{"ZeroSeeds", "{first: 2001, count: 4}", "{first: 2001, count: 0}",
                "t.yaml:9: key 'seeds.tuning.count': must be >= 1"},
        BadCase{"TuningTwice", "key: gains.z.force", "key: states.search.outputs.z.velocity",
                "t.yaml:6: key 'parameters.1.key': 'states.search.outputs.z.velocity' is tuned twice"},
        BadCase{"MissingTask", "task: " + kTask, "task: no_such_task.yaml",
                "t.yaml:2: key 'task': the task file does not load"},
        BadCase{"MissingSeeds", "seeds:\n", "seedz:\n", "t.yaml:8: key 'seedz': unknown key"},
        BadCase{"UnknownWeighting", "weighting: paper}", "weighting: papr}",
                "t.yaml:3: key 'runs.weighting': unknown value 'papr'; valid values are ["},
        BadCase{"UnknownWeightingInAList", "runs: {solver: active_set, weighting: paper}",
                "runs: [{weighting: paper}, {weighting: inertia, uncertainty_scale: -1}]",
                "t.yaml:3: key 'runs.1.uncertainty_scale': must be >= 0"},
        BadCase{"SetSeedsOverlapTheConfirmation", "runs: {solver: active_set, weighting: paper}",
                "runs: [{weighting: paper}, {weighting: inertia, tuning_seeds: {first: 7005, count: 20}}]",
                "t.yaml:3: key 'runs.1.tuning_seeds': seeds 7005-7024 overlap the confirmation seeds 7001-7010"},
        BadCase{"SetSeedsWithoutCount", "runs: {solver: active_set, weighting: paper}",
                "runs: {weighting: paper, tuning_seeds: {first: 3001, count: 0}}",
                "t.yaml:3: key 'runs.tuning_seeds.count': must be >= 1"},
        BadCase{"EmptyListOfRuns", "runs: {solver: active_set, weighting: paper}", "runs: []",
                "t.yaml:3: key 'runs': expected a map"},
        BadCase{"StartOutsideItsRange", "scale: log}", "scale: log, start: 0.1}",
                "t.yaml:6: key 'parameters.1.start': 0.1 is outside [2e-04, 0.002]"},
        BadCase{"WrongVersion", "version: 1", "version: 2", "t.yaml:1: key 'version': only version 1 exists"}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(TuningFile, SeveralSetsOfRuns) {
  const TuningFile one = parse_tuning_file(valid_text(), "t.yaml", ".");
  ASSERT_EQ(one.runs.size(), 1u);
  EXPECT_EQ(describe(one.runs[0]), "active_set, paper, quaternion, uncertainty scale 1");
  const TuningFile two = parse_tuning_file(
      replaced(valid_text(), "runs: {solver: active_set, weighting: paper}",
               "runs: [{weighting: paper, uncertainty_scale: 2}, {weighting: inertia, representation: zyz}]"),
      "t.yaml", ".");
  ASSERT_EQ(two.runs.size(), 2u);
  EXPECT_EQ(describe(two.runs[0]), "active_set, paper, quaternion, uncertainty scale 2");
  EXPECT_EQ(describe(two.runs[1]), "active_set, inertia, zyz, uncertainty scale 1");
  EXPECT_EQ(tuning_seeds_text(two), "2001-2004");
}

TEST(TuningFile, ASetOfRunsWithTuningSeedsOfItsOwn) {
  const TuningFile f = parse_tuning_file(replaced(valid_text(), "runs: {solver: active_set, weighting: paper}",
                                                  "runs: [{weighting: paper}, {weighting: paper, uncertainty_scale: 2, "
                                                  "tuning_seeds: {first: 3001, count: 50}}]"),
                                         "t.yaml", ".");
  ASSERT_EQ(f.runs.size(), 2u);
  EXPECT_EQ(tuning_seeds_of(f, f.runs[0]).first, 2001u);
  EXPECT_EQ(tuning_seeds_of(f, f.runs[0]).count, 4);
  EXPECT_EQ(tuning_seeds_of(f, f.runs[1]).first, 3001u);
  EXPECT_EQ(tuning_seeds_of(f, f.runs[1]).count, 50);
  // The set's seeds are part of its description, so of the cache's fingerprint and the reports.
  EXPECT_EQ(describe(f.runs[1]), "active_set, paper, quaternion, uncertainty scale 2, tuning seeds 3001-3050");
  EXPECT_EQ(tuning_seeds_text(f), "2001-2004 (runs.1: 3001-3050)");
  const TuningFile same_but_seeds =
      parse_tuning_file(replaced(valid_text(), "runs: {solver: active_set, weighting: paper}",
                                 "runs: [{weighting: paper}, {weighting: paper, uncertainty_scale: 2}]"),
                        "t.yaml", ".");
  EXPECT_NE(cache_fingerprint(f), cache_fingerprint(same_but_seeds));
}

TEST(TuningFile, AStartOtherThanTheTasksValue) {
  const TuningFile f =
      parse_tuning_file(replaced(valid_text(), "scale: log}", "scale: log, start: 1.0e-3}"), "t.yaml", ".");
  EXPECT_DOUBLE_EQ(f.start[1], 1.0e-3);
  EXPECT_DOUBLE_EQ(f.task_values[1], 5.0e-4);
  EXPECT_DOUBLE_EQ(f.start[0], f.task_values[0]);
  // With a start inside the range, the task's own value may lie outside it.
  const TuningFile g = parse_tuning_file(
      replaced(valid_text(), "min: -0.03, max: -0.005}", "min: -0.03, max: -0.02, start: -0.025}"), "t.yaml", ".");
  EXPECT_DOUBLE_EQ(g.start[0], -0.025);
}

TEST(TuningFile, TiedKeysTakeOneValue) {
  const std::string text =
      replaced(valid_text(), "{key: gains.z.force,", "{keys: [gains.z.force, gains.x.force, gains.y.force],");
  const TuningFile f = parse_tuning_file(text, "t.yaml", ".");
  ASSERT_EQ(f.parameters.size(), 2u);
  EXPECT_EQ(f.parameters[1].key_path, "gains.z.force");
  EXPECT_EQ(f.parameters[1].tied, (std::vector<std::string>{"gains.x.force", "gains.y.force"}));
  // Tied numbers must start equal; a key path is tuned once; key or keys, not both.
  EXPECT_NE(error_of(replaced(valid_text(), "{key: gains.z.force,", "{keys: [gains.z.force, gains.z.position],"))
                .find("t.yaml:6: key 'parameters.1.keys': 'gains.z.position' starts at 2 where 'gains.z.force' starts "
                      "at 5e-04: tied numbers must start equal"),
            std::string::npos);
  EXPECT_NE(error_of(replaced(valid_text(), "{key: gains.z.force,",
                              "{keys: [gains.z.force, states.search.outputs.z.velocity],"))
                .find("is tuned twice"),
            std::string::npos);
  EXPECT_NE(error_of(replaced(valid_text(), "{key: gains.z.force,", "{key: gains.z.force, keys: [gains.x.force],"))
                .find("give either key"),
            std::string::npos);
  EXPECT_NE(error_of(replaced(valid_text(), "{key: gains.z.force,", "{keys: [],")).find("non-empty list"),
            std::string::npos);
}

TEST(TuningFile, BobyqaNeedsTwoParameters) {
  std::string text = replaced(valid_text(), "  - {key: gains.z.force, min: 2.0e-4, max: 2.0e-3, scale: log}\n", "");
  text = replaced(text, "method: subplex", "method: bobyqa");
  EXPECT_NE(error_of(text).find("t.yaml:10: key 'optimizer.method': bobyqa needs two or more parameters"),
            std::string::npos)
      << error_of(text);
}

TEST(TuningFile, MissingAndMalformedFiles) {
  EXPECT_THROW(load_tuning_file("/no/such/tuning.yaml"), std::runtime_error);
  EXPECT_NE(error_of("version: 1\nparameters: [").find("t.yaml:"), std::string::npos);
  EXPECT_NE(error_of("- a list").find("a tuning file is a map"), std::string::npos);
}

// A copy of the shipped task, its URDF and its scene in a folder of the test's own, as the
// task names them (../robots, ../scenes), so that the test can edit the robot and the scene.
fs::path task_tree(const std::string& name) {
  const fs::path root = fs::temp_directory_path() / name;
  fs::remove_all(root);
  for (const char* dir : {"tasks", "robots", "scenes", "out"}) fs::create_directories(root / dir);
  const fs::path data(QUATASC_TEST_DATA_DIR);
  fs::copy_file(data / "tasks" / "estop_insertion.yaml", root / "tasks" / "estop_insertion.yaml");
  fs::copy_file(data / "robots" / "irb140.urdf", root / "robots" / "irb140.urdf");
  fs::copy_file(data / "scenes" / "estop.yaml", root / "scenes" / "estop.yaml");
  return root;
}

TEST(TuneCache, AnEditedSceneOrRobotFileIsAnotherProblemWhoseCacheIsRefused) {
  const fs::path root = task_tree("quatasc_tune_cache_test");
  const std::string text = replaced(valid_text(), kTask, "tasks/estop_insertion.yaml");
  const auto fingerprint = [&] { return cache_fingerprint(parse_tuning_file(text, "t.yaml", root.string())); };
  const std::string before = fingerprint();
  EXPECT_EQ(fingerprint(), before);  // the same files, the same problem
  const std::string cache = (root / "out" / "tune_cache.tsv").string();
  Evaluation e;
  e.values = {-0.01, 5.0e-4};
  e.runs.push_back(RunOutcome{2001, true, 18.0, 12.5, 0, true, "inserted"});
  append_cache(cache, before, e);
  ASSERT_EQ(read_cache(cache, before).size(), 1u);

  // The scene file edited (a comment here; a moved case in earnest): the task text is the
  // same, the problem is not.
  std::ofstream(root / "scenes" / "estop.yaml", std::ios::app) << "# edited\n";
  const std::string edited_scene = fingerprint();
  EXPECT_NE(edited_scene, before);
  try {
    read_cache(cache, edited_scene);
    FAIL() << "a cache of the scene before its edit was replayed";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(cache + ":1: this cache is of another tuning problem"), std::string::npos)
        << e.what();
  }
  std::ofstream(root / "robots" / "irb140.urdf", std::ios::app) << "<!-- edited -->\n";
  const std::string edited_robot = fingerprint();
  EXPECT_NE(edited_robot, before);
  EXPECT_NE(edited_robot, edited_scene);
  fs::remove_all(root);
}

std::string read_file(const fs::path& path) {
  std::ifstream in(path);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

TEST(TunedTask, QuotedAndFlowStyleFileNamesAreRewrittenForTheTunedTasksFolder) {
  const fs::path root = task_tree("quatasc_tuned_task_paths_test");
  const std::string shipped = read_file(root / "tasks" / "estop_insertion.yaml");
  const std::string block_urdf = "  urdf: ../robots/irb140.urdf\n";
  const std::string robot_lines = block_urdf +
                                  "  base_link: base_link\n"
                                  "  tip_link: tool0                    # the flange; o2 is fixed to it\n";
  const std::vector<std::pair<std::string, std::string>> forms{
      {"quoted", replaced(replaced(shipped, block_urdf, "  urdf: \"../robots/irb140.urdf\"\n"),
                          "scene: ../scenes/estop.yaml", "scene: '../scenes/estop.yaml'")},
      {"flow", replaced(replaced(shipped, robot_lines,
                                 "  {urdf: '../robots/irb140.urdf', base_link: base_link, tip_link: tool0,\n"),
                        "  initial_q_deg: [0, 20, 20, 0, 50, 0]", "   initial_q_deg: [0, 20, 20, 0, 50, 0]}")}};
  for (const auto& [form, task_text] : forms) {
    std::ofstream(root / "tasks" / (form + ".yaml")) << task_text;
    const std::string text = replaced(valid_text(), kTask, "tasks/" + form + ".yaml");
    const TuningFile file = parse_tuning_file(text, "t.yaml", root.string());
    // Two folders deeper than the task's: each name gains a "../".
    const fs::path destination = root / "out" / form / "tuned.yaml";
    fs::create_directories(destination.parent_path());
    const std::string tuned = tuned_task_text(file, file.start, "today", destination.string());
    EXPECT_EQ(find_task_word(tuned, "robot.urdf"), "../../robots/irb140.urdf") << form;
    EXPECT_EQ(find_task_word(tuned, "scene"), "../../scenes/estop.yaml") << form;
    std::ofstream(destination) << tuned;
    EXPECT_NO_THROW(assembly::load_task_file(destination.string())) << form;
  }
  fs::remove_all(root);
}

}  // namespace
}  // namespace quatasc::study
