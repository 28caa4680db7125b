// A toy QP backend and a toy redundancy weighting, registered in this test binary and edited
// nowhere else, are found wherever quatasc takes names: solvers::make and the weighting
// registry, task-file parsing, quatasc-bench's option checks and help lines, the sweep's
// defaults, and one run of the sweep itself (its children are forked, so they see what this
// process registered).

#include <quatasc/assembly/runner.hpp>
#include <quatasc/study/study.hpp>
#include "support/counting_allocator.hpp"

#include <quatasc/assembly/task_compiler.hpp>
#include <quatasc/assembly/task_file.hpp>
#include <quatasc/controller/weighting_registry.hpp>
#include <quatasc/robot/urdf.hpp>
#include <quatasc/solvers/registry/registry.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>

namespace quatasc {
namespace {

namespace fs = std::filesystem;

// The toy backend: active_set under another name, so that a run with it can insert.
class ToySolver final : public qp::Solver {
 public:
  const char* name() const override { return "toy_qp"; }
  qp::Capabilities capabilities() const override { return inner_->capabilities(); }
  void setup(const qp::Dimensions& dims) override { inner_->setup(dims); }
  qp::Status solve(const qp::Problem& problem, const qp::Solution* warm_start,
                   qp::Solution& solution) noexcept override {
    return inner_->solve(problem, warm_start, solution);
  }

 private:
  std::unique_ptr<qp::Solver> inner_ = solvers::make("active_set");
};

// The toy weighting: twice the paper's M at q = 0, scaled by 1 + |q|² elsewhere (a uniform
// scale: the same hard-row solution, so a run with it inserts; equal to no built-in, so a
// silent fallback would show; q-dependent, so the custom update path runs every sample).
const Eigen::VectorXd& toy_diagonal() {
  static const Eigen::VectorXd d = (Eigen::VectorXd(6) << 20, 20, 20, 2, 2, 2).finished();
  return d;
}

void register_toys() {
  static std::once_flag once;
  std::call_once(once, [] {
    solvers::register_backend(
        {"toy_qp", "a toy backend (active_set renamed)", [] { return std::make_unique<ToySolver>(); }});
    controller::register_weighting(
        {"toy_wrist", "a toy weighting: M = (1 + |q|^2) diag(20, 20, 20, 2, 2, 2)", [](const robot::RobotModel& model) {
           return controller::WeightingMatrix(
               model,
               [](const Eigen::VectorXd& q, Eigen::MatrixXd& M) {
                 M.setZero();
                 M.diagonal() = toy_diagonal() * (1.0 + q.squaredNorm());
               },
               false);
         }});
  });
}

bool contains(const std::vector<std::string>& names, const std::string& name) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(RegistryExtension, TheRegistriesMakeThem) {
  register_toys();
  EXPECT_EQ(solvers::available().back(), "toy_qp");
  EXPECT_STREQ(solvers::make("toy_qp")->name(), "toy_qp");
  EXPECT_NE(solvers::names_for_help().find("| toy_qp"), std::string::npos);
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
  EXPECT_EQ(controller::available_weightings().back(), "toy_wrist");
  // Registering twice, or a malformed name, is refused with the name in the message.
  EXPECT_THROW(solvers::register_backend({"toy_qp", "", [] { return std::make_unique<ToySolver>(); }}),
               std::invalid_argument);
  EXPECT_THROW(solvers::register_backend({"Toy QP", "", [] { return std::make_unique<ToySolver>(); }}),
               std::invalid_argument);
  EXPECT_THROW(
      controller::register_weighting(
          {"diagonal", "", [](const robot::RobotModel& m) { return controller::WeightingMatrix(m, toy_diagonal()); }}),
      std::invalid_argument);
  EXPECT_THROW(controller::register_weighting({"toy_wrist", "", nullptr}), std::invalid_argument);
}

TEST(RegistryExtension, TaskFilesNameThem) {
  register_toys();
  std::string text = read_file(assembly::default_task_file());
  const std::size_t at = text.find("  weighting:\n    diagonal: [10, 10, 10, 1, 1, 1]");
  ASSERT_NE(at, std::string::npos) << "the default task's weighting lines moved";
  text.replace(at, std::string("  weighting:\n    diagonal: [10, 10, 10, 1, 1, 1]").size(), "  weighting: toy_wrist");
  const std::size_t solver_at = text.find("solver: active_set");
  ASSERT_NE(solver_at, std::string::npos);
  text.replace(solver_at, std::string("solver: active_set").size(), "solver: toy_qp");
  const assembly::TaskSpec spec =
      assembly::parse_task(text, "toy.yaml", fs::path(assembly::default_task_file()).parent_path().string());
  EXPECT_EQ(spec.control.weighting.name, "toy_wrist");
  EXPECT_EQ(spec.control.solver, "toy_qp");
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
  EXPECT_NE(study::names_help(study::NameKind::kSolver, "QP backend").find("toy_qp"), std::string::npos);
  EXPECT_NE(study::names_help(study::NameKind::kWeighting, "weighting").find("toy_wrist"), std::string::npos);
  const study::Sweep defaults = study::Sweep::standard();
  EXPECT_TRUE(contains(defaults.solvers, "toy_qp"));
  EXPECT_TRUE(contains(defaults.resolutions, "toy_wrist"));
  EXPECT_EQ(defaults.representations, (std::vector<std::string>{"quaternion", "zyz", "xyz"}));
}

TEST(RegistryExtension, TheSweepRunsThem) {
  register_toys();
  study::Sweep o = study::Sweep::standard();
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
