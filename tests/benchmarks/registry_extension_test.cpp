// A toy QP backend, a toy redundancy weighting, a toy redundancy criterion and a toy output
// mode, an extension (toy_extension.cpp) loaded by this test binary and edited nowhere else,
// are found wherever quatasc takes names (docs/extending.md): their registries, task-file parsing and its messages,
// quatasc-bench's option checks and help lines, the sweep's valid names and defaults, and one
// run of the sweep itself on a task file that uses all four (its children are forked, so they
// see what this process registered). A backend is treated as its capabilities say: a toy
// without inequalities is refused by the hierarchy with the missing capability named.

#include <quatasc/assembly/extension.hpp>
#include <quatasc/assembly/runner.hpp>
#include <quatasc/study/study.hpp>
#include "support/counting_allocator.hpp"

#include <quatasc/assembly/task_compiler.hpp>
#include <quatasc/assembly/task_file.hpp>
#include <quatasc/controller/redundancy_registry.hpp>
#include <quatasc/controller/weighting_registry.hpp>
#include <quatasc/robot/urdf.hpp>
#include <quatasc/sim/scene_config.hpp>
#include <quatasc/solvers/hierarchy/hierarchy_solver.hpp>
#include <quatasc/solvers/registry/registry.hpp>
#include <quatasc/task/output_modes.hpp>
#include <quatasc/task/task_data.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace quatasc {
namespace {

namespace fs = std::filesystem;

// The toys are an extension (toy_extension.cpp, built with quatasc_add_extension()), loaded
// here as a researcher's program loads one: this binary registers nothing itself.
void register_toys() {
  static const assembly::Extension toys = assembly::load_extension(QUATASC_TOY_EXTENSION);
  ASSERT_EQ(toys.backends, (std::vector<std::string>{"toy_qp", "toy_eq_qp"}));
  ASSERT_EQ(toys.weightings, (std::vector<std::string>{"toy_wrist"}));
  ASSERT_EQ(toys.criteria, (std::vector<std::string>{"toy_centre"}));
  ASSERT_EQ(toys.output_modes, (std::vector<std::string>{"toy_spring"}));
}

task::ControlMode toy_spring_mode() { return task::parse_output_mode("toy_spring"); }

// The toy weighting's diagonal at q = 0 (toy_extension.cpp): twice the paper's.
const Eigen::VectorXd& toy_diagonal() {
  static const Eigen::VectorXd d = (Eigen::VectorXd(6) << 20, 20, 20, 2, 2, 2).finished();
  return d;
}

// A law for the refused registrations below.
double some_law(const task::ModeLawInput& in) noexcept { return in.gain * (in.reference - in.y); }

bool contains(const std::vector<std::string>& names, const std::string& name) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// `text` with `from` replaced by `to` (once; the test fails when the default task changed).
std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "the default task no longer has: " << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// The default task with all four toys: solver toy_qp, weighting toy_wrist, the criterion
// toy_centre, and output z of the first state (the approach) in mode toy_spring (its
// `reached` guard dropped: that guard is for position-controlled outputs).
std::string toy_task_text() {
  std::string text = read_file(assembly::default_task_file());
  text = replaced(text, "  weighting:\n    diagonal: [10, 10, 10, 1, 1, 1]",
                  "  weighting: toy_wrist\n  redundancy: [{criterion: toy_centre, weight: 0.001}]");
  text = replaced(text, "solver: active_set", "solver: toy_qp");
  text = replaced(text, "z: {mode: position, position: 0.015}", "z: {mode: toy_spring, spring_rest: 0.015, gain: 2.0}");
  text = replaced(text, "            - reached: {output: z, tolerance: 0.0005}\n", "");
  return text;
}

std::string default_task_dir() { return fs::path(assembly::default_task_file()).parent_path().string(); }

TEST(RegistryExtension, TheRegistriesMakeThem) {
  register_toys();
  EXPECT_TRUE(contains(solvers::backend_names(), "toy_qp"));
  EXPECT_EQ(solvers::backend_names().back(), "toy_eq_qp");  // registration order
  EXPECT_STREQ(solvers::make("toy_qp")->name(), "toy_qp");
  EXPECT_NE(solvers::backend_names_for_help().find("| toy_qp"), std::string::npos);
  const robot::RobotModel model =
      robot::load_urdf(std::string(QUATASC_TEST_DATA_DIR) + "/robots/irb140.urdf", "base_link", "tool0");
  const controller::WeightingMatrix M = controller::make_weighting("toy_wrist", model);
  EXPECT_TRUE(M.matrix().isApprox(Eigen::MatrixXd(toy_diagonal().asDiagonal())));
  EXPECT_EQ(M.name(), "toy_wrist");
  EXPECT_FALSE(M.is_diagonal());  // q-dependent
  controller::WeightingMatrix M_q = controller::make_weighting("toy_wrist", model);
  const Eigen::VectorXd q = Eigen::VectorXd::Constant(6, 0.5);
  EXPECT_TRUE(M_q.update(q).isApprox(Eigen::MatrixXd((toy_diagonal() * 2.5).asDiagonal())));
  {
    const test::AllocationCounter counter;  // a custom weighting's update allocates nothing
    for (int i = 0; i < 100; ++i) M_q.update(q);
    EXPECT_EQ(counter.count(), 0u);
  }
  EXPECT_EQ(controller::weighting_names().back(), "toy_wrist");
  EXPECT_EQ(controller::criterion_names().back(), "toy_centre");
  EXPECT_TRUE(controller::has_criterion("toy_centre"));
  EXPECT_NE(controller::criterion_names_for_help().find("toy_centre"), std::string::npos);
  EXPECT_EQ(task::output_mode_names().back(), "toy_spring");
  EXPECT_EQ(task::parse_output_mode("toy_spring"), toy_spring_mode());
  EXPECT_STREQ(task::to_string(toy_spring_mode()), "toy_spring");
  EXPECT_NE(task::output_mode_names_for_help().find("| toy_spring"), std::string::npos);
  try {
    task::parse_output_mode("toy_hover");
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("toy_spring]"), std::string::npos) << e.what();
  }
  // A mode needs a law, one reference key that is not an option, and scalar outputs.
  EXPECT_THROW(task::register_output_mode({"toy_bad", "", {"x"}, {true, false, false, false}, nullptr}),
               std::invalid_argument);
  EXPECT_THROW(task::register_output_mode({"toy_bad", "", {"gain"}, {true, false, false, false}, &some_law}),
               std::invalid_argument);
  EXPECT_THROW(task::register_output_mode({"toy_bad", "", {"x"}, {false, false, false, true}, &some_law}),
               std::invalid_argument);
  EXPECT_THROW(task::register_output_mode({"toy_spring", "", {"x"}, {true, false, false, false}, &some_law}),
               std::invalid_argument);
  // Registering twice, or a malformed name, is refused with the name in the message.
  EXPECT_THROW(solvers::register_backend({"toy_qp", "", [] { return solvers::make("active_set"); }}),
               std::invalid_argument);
  EXPECT_THROW(solvers::register_backend({"Toy QP", "", [] { return solvers::make("active_set"); }}),
               std::invalid_argument);
  EXPECT_THROW(
      controller::register_weighting(
          {"diagonal", "", [](const robot::RobotModel& m) { return controller::WeightingMatrix(m, toy_diagonal()); }}),
      std::invalid_argument);
  EXPECT_THROW(controller::register_weighting({"toy_wrist", "", nullptr}), std::invalid_argument);
}

// An extension that cannot register into this program's registries is refused with the reason,
// and the registries are unchanged: one linked against its own copy of quatasc's libraries (its
// calls bound inside it), and a file that is not there. Loading the right one twice registers once.
TEST(RegistryExtension, AnExtensionWithItsOwnRegistriesIsRefused) {
  const std::vector<std::string> backends = solvers::backend_names();
  try {
    assembly::load_extension(QUATASC_TOY_EXTENSION_OWN_COPY);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("quatasc_toy_extension_own_copy.so: registered nothing into this program's registries"),
              std::string::npos)
        << what;
    EXPECT_NE(what.find("quatasc_add_extension()"), std::string::npos) << what;
  }
  EXPECT_EQ(solvers::backend_names(), backends);
  try {
    assembly::load_extension("no_such_extension.so");
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "extension no_such_extension.so: no such file");
  }
  register_toys();
  const std::size_t count = solvers::backend_names().size();
  EXPECT_EQ(assembly::load_extension(QUATASC_TOY_EXTENSION).backends,
            (std::vector<std::string>{"toy_qp", "toy_eq_qp"}));
  EXPECT_EQ(solvers::backend_names().size(), count);
  ASSERT_EQ(assembly::loaded_extensions().size(), 1u);
  EXPECT_EQ(assembly::loaded_extensions()[0].path, fs::canonical(QUATASC_TOY_EXTENSION).string());
}

// A backend gets the treatment its capabilities ask for, whatever its name: the cascade of
// QPs runs on the toy that has inequalities, and refuses the one without, naming what is missing.
TEST(RegistryExtension, BackendsAreTreatedByTheirCapabilities) {
  register_toys();
  EXPECT_TRUE(solvers::make("toy_qp")->capabilities().inequalities);
  EXPECT_NE(solvers::make_hierarchy("toy_qp"), nullptr);
  try {
    solvers::make_hierarchy("toy_eq_qp");
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("'toy_eq_qp' does not declare qp::Capabilities::inequalities"), std::string::npos) << what;
    EXPECT_NE(what.find("toy_qp"), std::string::npos) << what;  // listed among the backends that do
    EXPECT_EQ(what.find("pinv,"), std::string::npos) << what;
  }
}

// The toy mode's law runs in the task layer's per-sample rates, allocation-free, on the
// outputs its row names, and Task::check_mode lists it.
TEST(RegistryExtension, TheToyModeRunsItsLaw) {
  register_toys();
  const assembly::TaskSpec spec = assembly::load_task_file(assembly::default_task_file());
  const robot::RobotModel model = robot::load_urdf(spec.robot.urdf, spec.robot.base_link, spec.robot.tip_link);
  const sim::SceneConfig scene = sim::load_scene(spec.scene);
  const task::Task task =
      assembly::compile_task(spec, assembly::compile_chain(spec, assembly::parse_representation("quaternion")),
                             model.dof(), scene.X_W_B, scene.sensor.X_F_S);
  const int z = task.find_output("z"), wx = task.find_output("wx");
  ASSERT_GE(z, 0);
  ASSERT_GE(wx, 0);
  EXPECT_TRUE(task.supports(z, toy_spring_mode()));
  EXPECT_FALSE(task.supports(wx, toy_spring_mode()));  // an angular velocity: built-in modes only
  try {
    task.check_mode(z, task::ControlMode::kTorque);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("toy_spring"), std::string::npos) << e.what();
  }
  task::TaskData data(task);
  ASSERT_TRUE(task::set_mode(task, data, z, toy_spring_mode()));
  data.commands[static_cast<std::size_t>(z)].position = 0.015;
  data.commands[static_cast<std::size_t>(z)].position_gain = 2.0;
  data.y[z] = 0.010;
  data.generalized_force[z] = 3.0;
  {
    const test::AllocationCounter counter;
    for (int i = 0; i < 100; ++i) task::update_rates(task, data, 0.004);
    EXPECT_EQ(counter.count(), 0u);
  }
  EXPECT_DOUBLE_EQ(data.ydot_d[z], 2.0 * (0.015 - 0.010) - 1e-4 * 3.0);
}

TEST(RegistryExtension, TaskFilesNameThem) {
  register_toys();
  const std::string text = toy_task_text();
  const assembly::TaskSpec spec = assembly::parse_task(text, "toy.yaml", default_task_dir());
  EXPECT_EQ(spec.control.weighting.name, "toy_wrist");
  EXPECT_EQ(spec.control.solver, "toy_qp");
  ASSERT_EQ(spec.control.redundancy.size(), 1u);
  EXPECT_EQ(spec.control.redundancy[0].criterion, "toy_centre");
  const auto z = std::find_if(spec.states[0].outputs.begin(), spec.states[0].outputs.end(),
                              [](const assembly::OutputModeSpec& m) { return m.output == "z"; });
  ASSERT_NE(z, spec.states[0].outputs.end());
  EXPECT_EQ(z->mode, toy_spring_mode());
  EXPECT_EQ(z->reference, 0.015);
  EXPECT_EQ(z->gain.value_or(0.0), 2.0);
  // Its messages name the toys too: a wrong key lists the mode's reference key, an unknown
  // mode or criterion lists the toy with the built-ins, a toy mode on an angular output is refused.
  const auto message_of = [](const std::string& bad) -> std::string {
    try {
      assembly::parse_task(bad, "toy.yaml", default_task_dir());
    } catch (const assembly::TaskFileError& e) {
      return e.what();
    }
    return "(no error)";
  };
  const std::string wrong_key = message_of(replaced(text, "spring_rest: 0.015", "position: 0.015"));
  EXPECT_NE(wrong_key.find("mode toy_spring takes [spring_rest]"), std::string::npos) << wrong_key;
  const std::string unknown_mode = message_of(replaced(text, "mode: toy_spring", "mode: toy_hover"));
  EXPECT_NE(unknown_mode.find("toy_spring"), std::string::npos) << unknown_mode;
  EXPECT_NE(unknown_mode.find("toy.yaml:"), std::string::npos) << unknown_mode;
  const std::string unknown_criterion = message_of(replaced(text, "criterion: toy_centre", "criterion: toy_edge"));
  EXPECT_NE(unknown_criterion.find("toy_centre"), std::string::npos) << unknown_criterion;
  const std::string angular =
      message_of(replaced(text, "wx: {mode: position}", "wx: {mode: toy_spring, spring_rest: 0}"));
  EXPECT_NE(angular.find("mode toy_spring does not apply to output 'wx'"), std::string::npos) << angular;
  const robot::RobotModel model = robot::load_urdf(spec.robot.urdf, spec.robot.base_link, spec.robot.tip_link);
  EXPECT_TRUE(
      assembly::make_weighting(spec, "", model).matrix().isApprox(Eigen::MatrixXd(toy_diagonal().asDiagonal())));
  // An unknown name still fails at its line, and the message lists the toy with the rest.
  std::string bad = text;
  bad.replace(bad.find("weighting: toy_wrist"), std::string("weighting: toy_wrist").size(), "weighting: toy_elbow");
  try {
    assembly::parse_task(bad, "toy.yaml", ".");
    FAIL() << "no error";
  } catch (const assembly::TaskFileError& e) {
    EXPECT_NE(std::string(e.what()).find("toy_wrist"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("toy.yaml:"), std::string::npos) << e.what();
  }
}

TEST(RegistryExtension, TheBenchOptionsAndHelpListThem) {
  register_toys();
  EXPECT_NO_THROW(study::check_names({"toy_qp", "active_set"}, study::NameKind::kSolver, "--solvers"));
  EXPECT_NO_THROW(study::check_names({"toy_wrist"}, study::NameKind::kWeighting, "--weighting"));
  EXPECT_THROW(study::check_names({"toy_elbow"}, study::NameKind::kWeighting, "--weighting"), std::invalid_argument);
  EXPECT_NO_THROW(study::check_names({"toy_wrist", "toy_centre"}, study::NameKind::kRedundancy, "--weightings"));
  EXPECT_TRUE(contains(study::valid_names(study::NameKind::kSolver), "toy_qp"));
  EXPECT_TRUE(contains(study::valid_names(study::NameKind::kRedundancy), "toy_centre"));
  EXPECT_NE(study::names_help(study::NameKind::kRedundancy, "resolution").find("toy_centre"), std::string::npos);
  try {
    study::check_names({"toy_edge"}, study::NameKind::kRedundancy, "--weightings");
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("toy_wrist, "), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("toy_centre]"), std::string::npos) << e.what();
  }
  EXPECT_NE(study::names_help(study::NameKind::kSolver, "QP backend").find("toy_qp"), std::string::npos);
  EXPECT_NE(study::names_help(study::NameKind::kWeighting, "weighting").find("toy_wrist"), std::string::npos);
  const study::Sweep defaults = study::Sweep::standard();
  EXPECT_TRUE(contains(defaults.solvers, "toy_qp"));
  EXPECT_TRUE(contains(defaults.resolutions, "toy_wrist"));
  EXPECT_TRUE(contains(defaults.resolutions, "toy_centre"));  // the redundancy axis: weightings and criteria
  EXPECT_EQ(defaults.representations, (std::vector<std::string>{"quaternion", "zyz", "xyz"}));
}

TEST(RegistryExtension, TheSweepRunsThem) {
  register_toys();
  // The toy task file beside the shipped ones (its robot and scene paths are relative).
  const std::string toy_file = (fs::path(QUATASC_BINARY_DIR) / "test_runs" / "registry_extension_task.yaml").string();
  fs::create_directories(fs::path(toy_file).parent_path());
  {
    std::string text = toy_task_text();
    const std::string dir = fs::absolute(default_task_dir()).string();
    text = replaced(text, "urdf: ../robots/irb140.urdf", "urdf: " + dir + "/../robots/irb140.urdf");
    text = replaced(text, "scene: ../scenes/estop.yaml", "scene: " + dir + "/../scenes/estop.yaml");
    std::ofstream(toy_file) << text;
  }
  study::Sweep o = study::Sweep::standard();
  o.task_file = toy_file;
  o.solvers = {"toy_qp"};
  o.resolutions = {"toy_wrist"};
  o.representations = {"quaternion"};
  o.seeds = 1;
  study::RunPolicy policy;
  policy.execution = study::Execution::kProcesses;
  policy.jobs = 1;
  const study::Results r = study::run(o, policy);
  ASSERT_EQ(r.runs.size(), 1u);
  EXPECT_EQ(r.runs[0].solver, "toy_qp");
  EXPECT_EQ(r.runs[0].resolution, "toy_wrist");
  EXPECT_TRUE(r.runs[0].success) << r.runs[0].reason;
  EXPECT_EQ(r.runs[0].metric("qp_not_solved"), 0.0);
  EXPECT_GT(r.runs[0].metric("peak_force_N"), 5.0);  // it pressed the button in
}

}  // namespace
}  // namespace quatasc
