// The code blocks of docs/cpp_guide.md, compiled and run so that they cannot rot: each block's
// lines appear below in order (tests/docs/run_doc_blocks.py checks it, test docs.page.cpp_guide),
// with the set-up a block leaves out between them and the checks after them that make each a test
// that can fail. Run from the source tree (the blocks' paths are relative to it).
#include <quatasc/quatasc.hpp>
#include <quatasc/study/tune.hpp>
#include <quatasc/study/tune_assembly.hpp>
#include <quatasc/study/tuning_file.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <utility>

using namespace quatasc;

namespace {

// The e-stop chain and task of tests/task/readme_example.cpp (docs/cpp_guide.md#cpp-task-rows).
task::Task estop_task(const robot::RobotModel& robot) {
  using Eigen::Vector3d;
  using T = Eigen::Translation3d;
  chain::ChainBuilder chain;
  chain.world_to_o1(Eigen::Isometry3d(T(0.42, 0.08, 0.05)))
      .fixed("case_to_hole", Eigen::Isometry3d(T(0.04, 0.03, 0.05)))
      .frame_f1()
      .translation("x", Vector3d::UnitX())
      .translation("y", Vector3d::UnitY())
      .translation("z", Vector3d::UnitZ())
      .euler("Q", geometry::EulerSequence::ZYZ, Vector3d(-M_PI / 2, 36 * M_PI / 180, M_PI / 2))
      .frame_f2()
      .fixed("tip_to_gripper", Eigen::Isometry3d(T(0.02, 0.04, 0.13) * Eigen::AngleAxisd(M_PI, Vector3d::UnitX()) *
                                                 Eigen::AngleAxisd(0.4, Vector3d::UnitY())));
  task::TaskBuilder builder(chain.build(chain::Representation::kQuaternion), robot.dof());
  builder.grasp(Eigen::Isometry3d(T(0, 0, 0.025)))
      .feature_output("x", "x")
      .feature_output("y", "y")
      .feature_output("z", "z")
      .angular_velocity_output("wx", "Q", "x")
      .angular_velocity_output("wy", "Q", "y");
  return builder.build();
}

}  // namespace

TEST(CppGuide, RobotModel) {
  // docs/cpp_guide.md#cpp-robot
  auto robot = quatasc::robot::load_urdf("data/robots/irb140.urdf", "base_link", "tool0");
  Eigen::VectorXd q = Eigen::VectorXd::Zero(robot.dof());
  Eigen::Isometry3d X_BT = quatasc::robot::forward_kinematics(robot, q);  // (0.515, 0, 0.712) m
  auto J = quatasc::robot::jacobian(robot, q);  // 6×6, [linear; angular], base frame, at tool0
  Eigen::MatrixXd M = quatasc::robot::inertia_matrix(robot, q);
  Eigen::Quaterniond Q =
      quatasc::geometry::euler_to_quaternion(quatasc::geometry::EulerSequence::ZYZ, {-M_PI / 2, 0.63, M_PI / 2});

  EXPECT_LT((X_BT.translation() - Eigen::Vector3d(0.515, 0, 0.712)).norm(), 1e-12);
  EXPECT_EQ(J.rows(), 6);
  EXPECT_EQ(J.cols(), 6);
  EXPECT_TRUE(M.isApprox(M.transpose()));
  EXPECT_NEAR(Q.w(), 0.951, 1e-3);
  EXPECT_NEAR(Q.x(), 0.310, 1e-3);
}

TEST(CppGuide, ControllerStep) {
  const auto robot = robot::load_urdf("data/robots/irb140.urdf", "base_link", "tool0");
  task::Task task = estop_task(robot);
  const Eigen::VectorXd q = (Eigen::VectorXd(6) << 0.039, 0.557, 0.505, -1.580, -0.554, -1.244).finished();
  const Vector6d F_S = Vector6d::Zero();
  // docs/cpp_guide.md#cpp-controller
  controller::Controller ctrl(robot, std::move(task), controller::WeightingMatrix(robot, controller::Weighting::kPaper),
                              [] { return solvers::make("active_set"); });
  const controller::ControlStep& step = ctrl.update(q, F_S);  // no allocation, no throw

  EXPECT_EQ(step.qp_status, qp::Status::kSolved);
  EXPECT_FALSE(step.fallback);
  EXPECT_EQ(step.qdot.size(), 6);
  EXPECT_TRUE(step.qdot.allFinite());
}

TEST(CppGuide, QpBackend) {
  // docs/cpp_guide.md#cpp-qp
  quatasc::qp::Problem problem({6, 5, 0});  // n, n_eq, n_ineq: fill H, g, A_eq, b_eq, l, u
  for (int i = 0; i < 5; ++i) problem.A_eq(i, i) = 1.0, problem.A_eq(i, 5) = 1.0, problem.b_eq(i) = 0.1 * (i + 1);
  problem.l.setConstant(-1.0);
  problem.u.setConstant(1.0);
  auto solver = quatasc::solvers::make("active_set", {{"max_iterations", 50}, {"warm_start", 1}});
  solver->setup(problem.dimensions());
  quatasc::qp::Solution solution;
  solution.resize(problem.dimensions());
  if (solver->solve(problem, &solution, solution) != quatasc::qp::Status::kSolved) {
    FAIL() << "hold: q̇ = 0";
  }
  // solution.x, solution.y_eq, solution.active_b; solution.info.status, .iterations, .primal_residual

  EXPECT_EQ(solution.info.status, qp::Status::kSolved);
  EXPECT_LT((problem.A_eq * solution.x - problem.b_eq).norm(), 1e-10);
  EXPECT_LT(solution.info.primal_residual, 1e-10);
}

TEST(CppGuide, Hierarchy) {
  // docs/cpp_guide.md#cpp-hierarchy
  quatasc::qp::Hierarchy h({6, {1, 1, 1, 1, 1, 2, 2, 2, 2, 2, 2}});  // n, level of every row
  // fill h.A, h.row_lower / h.row_upper (equal: an equality), h.x_lower / h.x_upper, h.H, h.g
  h.A.setZero();
  for (int i = 0; i < 5; ++i) h.A(i, i) = 1.0, h.row_lower(i) = h.row_upper(i) = 0.1;  // level 1: x_i = 0.1
  for (int i = 0; i < 6; ++i) h.A(5 + i, i) = 1.0, h.row_lower(5 + i) = h.row_upper(5 + i) = -0.2;  // level 2
  h.x_lower.setConstant(-1.0);
  h.x_upper.setConstant(1.0);
  quatasc::solvers::HierarchySolver solver("active_set");  // or "ipopt" (the reference)
  solver.setup(h.dimensions());
  quatasc::qp::HierarchySolution s;
  s.resize(h.dimensions());
  if (solver.solve(h, s) != quatasc::qp::Status::kSolved) {
    FAIL() << "infeasible hard rows, or a backend failure: x = 0";
  }
  // s.x, s.level_residuals[k - 1] = Σ sᵢ² of level k, s.qp_solves

  for (int i = 0; i < 5; ++i) EXPECT_NEAR(s.x(i), 0.1, 1e-8);  // level 1 met exactly
  EXPECT_NEAR(s.x(5), -0.2, 1e-8);                             // level 2 where level 1 leaves room
  EXPECT_NEAR(s.level_residuals[0], 0.0, 1e-12);
  EXPECT_NEAR(s.level_residuals[1], 5 * 0.3 * 0.3, 1e-8);
}

TEST(CppGuide, SimulatedScene) {
  const auto robot = robot::load_urdf("data/robots/irb140.urdf", "base_link", "tool0");
  const Eigen::VectorXd q0 = (Eigen::VectorXd(6) << 0, 20, 20, 0, 50, 0).finished() * M_PI / 180;
  const Eigen::VectorXd qdot = Eigen::VectorXd::Zero(6);
  const std::uint64_t seed = 7;
  // docs/cpp_guide.md#cpp-sim
  auto cfg = quatasc::sim::load_scene("data/scenes/estop.yaml");
  quatasc::sim::EstopScene scene(cfg, robot, q0, quatasc::sim::draw_uncertainty(cfg, seed));
  const auto r = scene.step(qdot);  // 4 ms: servo → FK → 8 Bullet steps → F/T sensor
  // *r.q, *r.qdot measured; r.sensor->wrench = (f; τ) the environment exerts on the tool, at o2, in o2
  scene.release();  // state 6: the button stays where it is

  EXPECT_TRUE(r.physics_ok);
  EXPECT_LT((*r.q - q0).norm(), 1e-9);  // commanded to stand still
  EXPECT_TRUE(r.sensor->wrench.allFinite());
  EXPECT_LT(r.sensor->wrench.head<3>().norm(), 2.0);  // tared, hanging free: bias and noise only [N]
}

TEST(Extending, AHierarchyFactoryInTheControllerSettings) {
  // docs/extending.md: the cascade of QPs on a registry backend, as task files' controllers get it
  quatasc::controller::ControllerSettings settings;
  settings.priority_levels = 2;
  settings.make_hierarchy = [] { return quatasc::solvers::make_hierarchy("active_set"); };

  // The factory's solver meets level 1 (x0 = 0.3) exactly and level 2 (x0 + x1 = 1) where level 1 leaves room.
  std::unique_ptr<qp::HierarchySolver> solver = settings.make_hierarchy();
  ASSERT_NE(solver, nullptr);
  qp::Hierarchy h({2, {1, 2}});
  h.A.setZero();
  h.A(0, 0) = 1.0, h.row_lower(0) = h.row_upper(0) = 0.3;
  h.A(1, 0) = 1.0, h.A(1, 1) = 1.0, h.row_lower(1) = h.row_upper(1) = 1.0;
  h.x_lower.setConstant(-1.0);
  h.x_upper.setConstant(1.0);
  solver->setup(h.dimensions());
  qp::HierarchySolution s;
  s.resize(h.dimensions());
  ASSERT_EQ(solver->solve(h, s), qp::Status::kSolved);
  EXPECT_NEAR(s.x(0), 0.3, 1e-8);
  EXPECT_NEAR(s.x(1), 0.7, 1e-8);
}

namespace {

// docs/tuning.md#tuning-library, the whole tune: compiled here, not run (the shipped tuning file
// takes tens of minutes; tests/study/tune_run_test.cpp runs a tiny real tune through run_tune).
[[maybe_unused]] quatasc::study::TuneReport tune_the_shipped_file() {
  // A tune of a task file with assembly runs, as the program does it.
  quatasc::study::TuningFile file = quatasc::study::load_tuning_file("data/tuning/estop_fast.yaml");
  quatasc::study::TuneRunOptions options;
  options.out_dir = "results/tune";
  options.jobs = 2;
  quatasc::study::TuneReport report = quatasc::study::run_tune(file, options);
  return report;
}

}  // namespace

TEST(Tuning, TheEngineAloneFindsTheBowlsMinimum) {
  // docs/tuning.md#tuning-library, the engine on its own evaluator
  // Or the engine alone, on any evaluator (here a toy bowl with its minimum at x = 0.3).
  quatasc::study::Evaluator bowl = [](const std::vector<double>& v) {
    quatasc::study::RunOutcome r;
    r.success = true;
    r.cycle_time_s = 2.0 + (v[0] - 0.3) * (v[0] - 0.3);
    return std::vector<quatasc::study::RunOutcome>{r};
  };
  quatasc::study::TuneResult best =
      quatasc::study::tune({{"x", 0.0, 1.0, quatasc::study::ParameterScale::kLinear, {}}}, {0.9}, bowl, {}, {}, {});

  ASSERT_TRUE(best.best.score.feasible);
  EXPECT_NEAR(best.best.values[0], 0.3, 1e-2);
  EXPECT_NEAR(best.start.values[0], 0.9, 1e-12);
  EXPECT_LT(best.best.score.penalised, best.start.score.penalised);
}

TEST(Tuning, TheDocumentedTuningFileIsValid) {
  // docs/tuning.md: the example tuning file, read as if it were data/tuning/example.yaml
  const std::string text = R"yaml(
version: 1
task: ../tasks/estop_insertion.yaml        # relative to the tuning file
runs: {solver: active_set, weighting: paper, representation: quaternion, uncertainty_scale: 1.0}
parameters:
  - {key: states.search.outputs.z.velocity, min: -0.03, max: -0.005}     # linear scale
  - {key: states.reorient.outputs.wx.gain, min: 0.2, max: 4.0, scale: log}
objective: {sigma_weight: 3, failure_penalty_s: 30}
constraints: {min_success_rate: 0.99, wilson_lower_bound: false, max_peak_force_N: 30,
              no_qp_failure: true, joint_limits_respected: true}
seeds: {tuning: {first: 8001, count: 20}, confirmation: {first: 9001, count: 500}}
optimizer: {method: subplex, max_evaluations: 150, global_evaluations: 0, initial_step: 0.3}
)yaml";
  const quatasc::study::TuningFile file =
      quatasc::study::parse_tuning_file(text, "data/tuning/example.yaml", "data/tuning");
  ASSERT_EQ(file.parameters.size(), 2u);
  EXPECT_EQ(file.parameters[0].key_path, "states.search.outputs.z.velocity");
  EXPECT_EQ(file.parameters[1].scale, quatasc::study::ParameterScale::kLog);
  EXPECT_DOUBLE_EQ(file.start[0], -0.01);  // the shipped task's 10 mm/s down in search
  EXPECT_EQ(file.tuning_seeds.first, 8001);
  EXPECT_EQ(file.confirmation_seeds.count, 500);
  EXPECT_EQ(file.optimizer.max_evaluations, 150);
}
