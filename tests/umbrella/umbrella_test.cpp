// A consumer of the documented API: only <quatasc/quatasc.hpp> is included, and one call
// per layer (geometry, robot, chain, task, qp, solvers, controller, sim, assembly, study) is made
// and checked. A second test reads the umbrella header and checks that it includes every
// public header (include/quatasc/**.hpp and solvers/*/*.hpp, except a backend's
// internal ones), so a new header cannot be forgotten.

#include <quatasc/quatasc.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

using namespace quatasc;

TEST(Umbrella, EveryLayerIsUsableThroughTheOneHeader) {
  // geometry
  const Eigen::Vector3d angles(-0.5, 0.63, 0.4);
  const Eigen::Quaterniond Q = geometry::euler_to_quaternion(geometry::EulerSequence::ZYZ, angles);
  EXPECT_LT((geometry::quaternion_to_euler(geometry::EulerSequence::ZYZ, Q) - angles).norm(), 1e-12);

  // robot (quatasc::urdf loads, quatasc::core computes)
  const assembly::TaskSpec spec =
      assembly::load_task_file(std::string(QUATASC_TEST_DATA_DIR) + "/tasks/estop_insertion.yaml");
  const robot::RobotModel model = robot::load_urdf(spec.robot.urdf, spec.robot.base_link, spec.robot.tip_link);
  ASSERT_EQ(model.dof(), 6);
  const Eigen::Isometry3d X0 = robot::forward_kinematics(model, Eigen::VectorXd::Zero(6));
  EXPECT_LT((X0.translation() - Eigen::Vector3d(0.515, 0.0, 0.712)).norm(), 1e-9);

  // sim: the scene file, and the scene the task's frames are compiled with
  const sim::SceneConfig scene_config = sim::load_scene(spec.scene);
  EXPECT_GT(sim::tool_mass_properties(scene_config, true).mass, 0.0);
  sim::EstopScene scene(scene_config, model, spec.robot.initial_q, sim::no_uncertainty(1));

  // chain and task, compiled by the assembly layer from the task file
  chain::FeatureChain chain = assembly::compile_chain(spec, assembly::parse_representation("quaternion"));
  EXPECT_EQ(chain.num_velocities(), 6);
  task::Task task =
      assembly::compile_task(spec, std::move(chain), model.dof(), scene_config.X_W_B, scene.sensor_in_flange());
  ASSERT_GT(task.num_outputs(), 0);

  // qp and solvers: a 2-variable problem, solved by every backend of the registry
  const std::vector<std::string> names = solvers::backend_names();
  EXPECT_EQ(names.size(), 3u);
  qp::Problem problem({2, 1, 0});
  problem.H = Eigen::Matrix2d::Identity();
  problem.g.setOnes();
  problem.A_eq << 1.0, 1.0;
  problem.b_eq << 1.0;
  for (const std::string& name : names) {
    auto solver = solvers::make(name);
    solver->setup(problem.dimensions());
    qp::Solution solution;
    solution.resize(problem.dimensions());
    ASSERT_EQ(solver->solve(problem, nullptr, solution), qp::Status::kSolved) << name;
    EXPECT_NEAR(solution.x[0], 0.5, 1e-6) << name;
  }

  // controller: one sample of the compiled task, every output held where it is
  controller::Controller ctrl(model, std::move(task), controller::WeightingMatrix(model, controller::Weighting::kPaper),
                              [] { return solvers::make("active_set"); });
  const task::Task& t = ctrl.task();
  for (int i = 0; i < t.num_outputs(); ++i) task::set_mode(t, ctrl.task_data(), i, task::ControlMode::kPosition);
  const controller::ControlStep& step = ctrl.update(spec.robot.initial_q, Vector6d::Zero());
  EXPECT_EQ(step.qp_status, qp::Status::kSolved);
  EXPECT_FALSE(step.fallback);
  EXPECT_TRUE(step.qdot.allFinite());

  // study statistics (plain C++)
  const study::stats::Interval w = study::stats::wilson_interval(5, 10);
  EXPECT_LT(w.lo, 0.5);
  EXPECT_GT(w.hi, 0.5);
}

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(Umbrella, IncludesEveryPublicHeader) {
  namespace fs = std::filesystem;
  const fs::path root(QUATASC_SOURCE_DIR);
  const std::string umbrella = read_text(root / "include/quatasc/quatasc.hpp");
  ASSERT_FALSE(umbrella.empty());
  std::vector<std::string> headers;  // as included: quatasc/<layer>/<file>.hpp
  for (const auto& entry : fs::recursive_directory_iterator(root / "include"))
    if (entry.path().extension() == ".hpp")
      headers.push_back(fs::relative(entry.path(), root / "include").generic_string());
  for (const auto& entry : fs::recursive_directory_iterator(root / "solvers"))
    if (entry.path().extension() == ".hpp")
      headers.push_back("quatasc/solvers/" + fs::relative(entry.path(), root / "solvers").generic_string());
  EXPECT_GT(headers.size(), 40u);
  int internal = 0;
  for (const std::string& h : headers) {
    if (h == "quatasc/quatasc.hpp") continue;
    // A backend's internal headers (installed beside its public one, their \file comment
    // starting "Internal to ...") are not API: the umbrella must not include them.
    const fs::path file = h.rfind("quatasc/solvers/", 0) == 0 ? root / "solvers" / h.substr(16) : root / "include" / h;
    if (read_text(file).substr(0, 200).find("\n/// Internal to ") != std::string::npos) {
      ++internal;
      EXPECT_EQ(umbrella.find("#include <" + h + ">"), std::string::npos) << h << " is internal";
      continue;
    }
    EXPECT_NE(umbrella.find("#include <" + h + ">"), std::string::npos) << h << " is missing from quatasc.hpp";
  }
  EXPECT_EQ(internal, 2);  // solvers/active_set: dual_engine.hpp, gram_factor.hpp
}

}  // namespace
