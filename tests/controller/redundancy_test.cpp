// Priorities and redundancy criteria in the controller (controller.hpp, redundancy.hpp) on
// the e-stop task compiled from its file: the criteria's gradients against finite
// differences of their potentials, a level-1 task met exactly whatever the criteria ask, a
// conflicting level 2 that gives way to level 1, and each criterion moving the robot the
// way it should over a kinematic run (q += h q̇) that holds the task's pose.

#include <quatasc/controller/controller.hpp>
#include <quatasc/controller/redundancy_registry.hpp>
#include <quatasc/robot/robot_model.hpp>
#include <quatasc/solvers/hierarchy/hierarchy_solver.hpp>
#include <quatasc/solvers/registry/registry.hpp>

#include "fixtures/estop_task_file.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

namespace quatasc {
namespace {

namespace qc = controller;

using Estop = test::EstopTaskFile;

const Estop& estop() {
  static const Estop e("estop_insertion.yaml");
  return e;
}

// A configuration near the start with every joint off its initial value (so that no
// gradient vanishes by symmetry).
Eigen::VectorXd test_q() {
  Eigen::VectorXd q = estop().initial_q();
  for (Eigen::Index j = 0; j < q.size(); ++j) q[j] += 0.05 * static_cast<double>(j + 1);
  return q;
}

qc::ControllerSettings settings_with(std::vector<qc::RedundancyTerm> terms, int levels = 0) {
  qc::ControllerSettings s;
  s.sample_period = estop().sample_period();
  s.priority_levels = levels;
  s.redundancy = std::move(terms);
  s.make_hierarchy = [] { return solvers::make_hierarchy("active_set"); };
  return s;
}

qc::Controller make_controller(const qc::ControllerSettings& settings,
                               qc::Weighting weighting = qc::Weighting::kPaper) {
  const Estop& e = estop();
  return qc::Controller(
      e.model(), e.make_task(), qc::WeightingMatrix(e.model(), weighting), [] { return solvers::make("active_set"); },
      settings);
}

// The first `held` outputs hold the pose reached at q (ẏd = 0), the others are free. 5:
// go_to_start's modes (x, y, z, wx, wy; a redundancy of 1); 3: only the tip position (3).
void hold_pose(qc::Controller& c, const Eigen::VectorXd& q, int held = 5) {
  c.measure(q, Vector6d::Zero());
  const task::Task& t = c.task();
  task::TaskData& d = c.task_data();
  for (int i = 0; i < 6; ++i)
    task::set_mode(t, d, i, i < held ? task::ControlMode::kPosition : task::ControlMode::kFree);
  task::hold_current(t, d);
}

// The inputs of a criterion at q, from a controller's measure().
qc::CriterionInput input_at(qc::Controller& c, const Eigen::VectorXd& q, Eigen::VectorXd& q_store) {
  c.measure(q, Vector6d::Zero());
  q_store = q;
  qc::CriterionInput in;
  in.model = &estop().model();
  in.task = &c.task();
  in.task_data = &c.task_data();
  in.kinematics = &c.robot_data();
  in.q = &q_store;
  return in;
}

TEST(RedundancyCriteria, RegistryListsTheFourAndRejectsUnknownNames) {
  const std::vector<std::string> names = qc::criterion_names();  // the built-ins first, then any registered
  ASSERT_GE(names.size(), 4u);
  EXPECT_EQ(std::vector<std::string>(names.begin(), names.begin() + 4),
            (std::vector<std::string>{"joint_limits", "manipulability", "posture", "kinetic_energy"}));
  std::string listed;
  for (const std::string& n : names) listed += (listed.empty() ? "" : ", ") + n;
  const task::Task t = estop().make_task();
  try {
    qc::make_criterion("joint_limit", {}, estop().model(), t);
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "unknown redundancy criterion 'joint_limit'; valid criteria are [" + listed + "]");
  }
  qc::CriterionSettings short_target;
  short_target.target = Eigen::VectorXd::Zero(2);
  EXPECT_THROW(qc::make_criterion("posture", short_target, estop().model(), t), std::invalid_argument);
}

// ∇φ of every potential criterion against central differences of φ, taken through the
// whole pipeline (a controller's measure() at q ± h e_j), h = 1e-5.
TEST(RedundancyCriteria, GradientsMatchFiniteDifferences) {
  const Estop& e = estop();
  const Eigen::VectorXd q = test_q();
  const task::Task task = e.make_task();
  for (const char* name : {"joint_limits", "posture", "manipulability"}) {
    qc::CriterionSettings s;
    s.target = e.initial_q();
    auto criterion = qc::make_criterion(name, s, e.model(), task);
    auto* potential = dynamic_cast<qc::PotentialCriterion*>(criterion.get());
    ASSERT_NE(potential, nullptr) << name;
    qc::Controller c = make_controller(settings_with({}, 1));
    hold_pose(c, q);  // the modes decide which rows are the task's (5 of them)
    Eigen::VectorXd q_store;
    qc::CriterionInput in = input_at(c, q, q_store);
    Eigen::VectorXd grad(q.size());
    ASSERT_TRUE(potential->gradient(in, grad)) << name;
    const double h = 1e-5;
    Eigen::VectorXd fd(q.size());
    for (Eigen::Index j = 0; j < q.size(); ++j) {
      Eigen::VectorXd qp = q, qm = q;
      qp[j] += h;
      qm[j] -= h;
      in = input_at(c, qp, q_store);
      const double vp = potential->value(in);
      in = input_at(c, qm, q_store);
      const double vm = potential->value(in);
      fd[j] = (vp - vm) / (2 * h);
    }
    EXPECT_GT(grad.norm(), 1e-3) << name << ": a gradient that vanishes tests nothing";
    EXPECT_LT((grad - fd).norm(), 1e-5 * std::max(1.0, fd.norm())) << name << "\n"
                                                                   << grad.transpose() << "\n"
                                                                   << fd.transpose();
  }
}

TEST(RedundancyCriteria, ManipulabilityIsThatOfTheActiveRows) {
  qc::Controller c = make_controller(settings_with({}, 1));
  hold_pose(c, test_q());
  const task::TaskData& d = c.task_data();
  Eigen::MatrixXd rows(5, d.A.cols());
  for (int i = 0; i < 5; ++i) rows.row(i) = d.A.row(i);
  const double expected = std::sqrt((rows * rows.transpose()).determinant());
  EXPECT_GT(expected, 1e-3);
  EXPECT_NEAR(qc::task_manipulability(d), expected, 1e-12 * expected);
  EXPECT_NEAR(qc::manipulability_of_rows(rows, 5), expected, 1e-12 * expected);
}

// Strong criteria pull hard, but A q̇ = ẏd of the level-1 rows holds to the solver's
// tolerance; and the criteria do change q̇ (in the null space).
TEST(Priorities, LevelOneIsMetExactlyWhateverTheCriteriaAsk) {
  const Eigen::VectorXd q = test_q();
  Eigen::VectorXd far = estop().initial_q();
  far.array() += 0.8;
  std::vector<qc::RedundancyTerm> terms(3);
  terms[0].criterion = "joint_limits";
  terms[0].weight = 1e3;
  terms[1].criterion = "posture";
  terms[1].weight = 1e3;
  terms[1].settings.target = far;
  terms[2].criterion = "manipulability";
  terms[2].weight = 1e2;
  qc::Controller with = make_controller(settings_with(terms));
  qc::Controller without = make_controller(settings_with({}, 1));
  for (qc::Controller* c : {&with, &without}) {
    hold_pose(*c, q);
    task::set_mode(c->task(), c->task_data(), 2, task::ControlMode::kVelocity);
    task::set_velocity_reference(c->task_data(), 2, -0.01);  // moving down, as in 'search'
  }
  const qc::ControlStep a = with.update(q, Vector6d::Zero());
  const qc::ControlStep b = without.update(q, Vector6d::Zero());
  ASSERT_EQ(a.qp_status, qp::Status::kSolved);
  ASSERT_EQ(b.qp_status, qp::Status::kSolved);
  ASSERT_TRUE(with.hierarchical());
  const task::TaskData& d = with.task_data();
  for (int i = 0; i < 5; ++i) {
    EXPECT_NEAR(d.A.row(i).dot(a.qdot), d.ydot_d[i], 1e-9) << "output " << i;
  }
  EXPECT_NEAR(d.ydot_d[2], -0.01, 1e-15);
  EXPECT_EQ(a.level_residuals.size(), 1);
  EXPECT_LT(a.level_residuals[0], 1e-18);
  EXPECT_FALSE(a.used_slack);
  EXPECT_GT((a.qdot - b.qdot).norm(), 1e-3) << "the criteria must move the null space";
}

// Without criteria, one priority level is today's QP: the same q̇.
TEST(Priorities, OneLevelWithoutCriteriaIsTheSingleQp) {
  const Eigen::VectorXd q = test_q();
  qc::ControllerSettings single;
  single.sample_period = estop().sample_period();
  qc::Controller one = make_controller(single);
  qc::Controller levels = make_controller(settings_with({}, 1));
  EXPECT_FALSE(one.hierarchical());
  EXPECT_TRUE(levels.hierarchical());
  for (qc::Controller* c : {&one, &levels}) {
    hold_pose(*c, q);
    task::set_mode(c->task(), c->task_data(), 0, task::ControlMode::kVelocity);
    task::set_velocity_reference(c->task_data(), 0, 0.02);
  }
  const Eigen::VectorXd a = one.update(q, Vector6d::Zero()).qdot;
  const Eigen::VectorXd b = levels.update(q, Vector6d::Zero()).qdot;
  EXPECT_LT((a - b).norm(), 1e-8 * a.norm()) << a.transpose() << "\n" << b.transpose();
  EXPECT_GT(a.norm(), 1e-3);
}

// Level 1 (the orientation) is met exactly while level 2 (x at 5 m/s, beyond what the joint
// velocity limits allow) gives way: its residual is positive and used_slack says so.
TEST(Priorities, AConflictingLevelTwoGivesWay) {
  const Eigen::VectorXd q = test_q();
  qc::Controller c = make_controller(settings_with({}, 2));
  hold_pose(c, q);
  task::TaskData& d = c.task_data();
  task::set_mode(c.task(), d, 0, task::ControlMode::kVelocity);
  task::set_velocity_reference(d, 0, 5.0);
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(task::set_priority(d, i, 2));
  EXPECT_FALSE(task::set_priority(d, 0, 0));
  const qc::ControlStep& s = c.update(q, Vector6d::Zero());
  ASSERT_EQ(s.qp_status, qp::Status::kSolved);
  ASSERT_EQ(s.level_residuals.size(), 2);
  EXPECT_LT(s.level_residuals[0], 1e-18);
  EXPECT_GT(s.level_residuals[1], 1.0);  // (5 m/s minus what the joints reach)²
  EXPECT_TRUE(s.used_slack);
  for (int i = 3; i < 5; ++i) EXPECT_NEAR(d.A.row(i).dot(s.qdot), d.ydot_d[i], 1e-9) << "output " << i;
  const Eigen::VectorXd vmax = estop().model().velocity_limits();
  for (Eigen::Index j = 0; j < s.qdot.size(); ++j) EXPECT_LE(std::abs(s.qdot[j]), vmax[j] * (1 + 1e-9));
}

struct RunResult {
  double start = 0.0, end = 0.0;  // the measure of the run at its first and last sample
  double pose_drift = 0.0;        // largest |y − y_start| of the held outputs x, y, z [m]
  int fallbacks = 0;
};

// 2 s of holding the tip position (x, y, z; the orientation free: a redundancy of 3) with
// a criterion (or none), integrating q += h q̇, measuring `measure(controller, q)` at both ends.
template <class Measure>
RunResult run_holding(const std::vector<qc::RedundancyTerm>& terms, Measure measure,
                      qc::Weighting weighting = qc::Weighting::kPaper) {
  Eigen::VectorXd q = test_q();
  qc::Controller c = make_controller(settings_with(terms, 1), weighting);
  hold_pose(c, q, 3);
  const Eigen::Vector3d y0 = c.task_data().y.head<3>();
  RunResult r;
  r.start = measure(c, q);
  const double h = estop().sample_period();
  for (int k = 0; k < 500; ++k) {
    const qc::ControlStep& s = c.update(q, Vector6d::Zero());
    r.fallbacks += s.fallback;
    q += h * s.qdot;
    r.pose_drift = std::max(r.pose_drift, (c.task_data().y.head<3>() - y0).cwiseAbs().maxCoeff());
  }
  c.measure(q, Vector6d::Zero());
  r.end = measure(c, q);
  return r;
}

qc::RedundancyTerm term(const char* name, double weight) {
  qc::RedundancyTerm t;
  t.criterion = name;
  t.weight = weight;
  return t;
}

TEST(RedundancyCriteria, JointLimitsMovesAwayFromTheNearestLimit) {
  const auto distance = [](const qc::Controller&, const Eigen::VectorXd& q) {
    return qc::joint_limit_distance(estop().model(), q);
  };
  const RunResult none = run_holding({}, distance);
  const RunResult jl = run_holding({term("joint_limits", 1.0)}, distance);
  EXPECT_EQ(jl.fallbacks, 0);
  EXPECT_NEAR(none.end, none.start, 1e-9) << "holding without a criterion does not move";
  EXPECT_GT(jl.end, none.end + 0.02) << jl.start << " -> " << jl.end;
  EXPECT_LT(jl.pose_drift, 1e-4);
}

TEST(RedundancyCriteria, PostureMovesTowardsItsTarget) {
  Eigen::VectorXd target = test_q();
  target[5] += 0.5;  // joint 6 turned: reachable in part through the free spin wz
  qc::RedundancyTerm t = term("posture", 1.0);
  t.settings.target = target;
  const auto distance = [&](const qc::Controller&, const Eigen::VectorXd& q) { return (q - target).norm(); };
  const RunResult r = run_holding({t}, distance);
  EXPECT_EQ(r.fallbacks, 0);
  EXPECT_LT(r.end, r.start - 0.05) << r.start << " -> " << r.end;
  EXPECT_LT(r.pose_drift, 1e-4);
}

TEST(RedundancyCriteria, ManipulabilityGrows) {
  const auto manipulability = [](const qc::Controller& c, const Eigen::VectorXd&) {
    return qc::task_manipulability(c.task_data());
  };
  qc::RedundancyTerm t = term("manipulability", 1.0);
  t.settings.gain = 5.0;
  const RunResult none = run_holding({}, manipulability);
  const RunResult r = run_holding({t}, manipulability);
  EXPECT_EQ(r.fallbacks, 0);
  EXPECT_NEAR(none.end, none.start, 1e-12);
  EXPECT_GT(r.end, r.start * 1.01) << r.start << " -> " << r.end;
  EXPECT_LT(r.pose_drift, 1e-4);
}

// With the task moving (z down), kinetic_energy lowers ½ q̇ᵀ M(q) q̇ against the identity
// weighting alone.
TEST(RedundancyCriteria, KineticEnergyLowersTheKineticEnergy) {
  const Eigen::VectorXd q = test_q();
  double energy[2] = {0.0, 0.0};
  for (int with = 0; with < 2; ++with) {
    std::vector<qc::RedundancyTerm> terms;
    if (with) terms.push_back(term("kinetic_energy", 100.0));
    qc::Controller c = make_controller(settings_with(terms, 1), qc::Weighting::kIdentity);
    hold_pose(c, q);
    task::set_mode(c.task(), c.task_data(), 2, task::ControlMode::kVelocity);
    task::set_velocity_reference(c.task_data(), 2, -0.05);
    task::set_mode(c.task(), c.task_data(), 4, task::ControlMode::kFree);  // two free directions
    const qc::ControlStep& s = c.update(q, Vector6d::Zero());
    ASSERT_EQ(s.qp_status, qp::Status::kSolved);
    const Eigen::MatrixXd M = robot::inertia_matrix(estop().model(), q);
    energy[with] = 0.5 * s.qdot.dot(M * s.qdot);
  }
  EXPECT_LT(energy[1], 0.99 * energy[0]) << energy[0] << " -> " << energy[1];
}

TEST(Priorities, ConfigurationErrors) {
  const Estop& e = estop();
  qc::ControllerSettings no_factory = settings_with({term("joint_limits", 1.0)});
  no_factory.make_hierarchy = nullptr;
  EXPECT_THROW(make_controller(no_factory), std::invalid_argument);
  EXPECT_THROW(make_controller(settings_with({term("joint_limits", -1.0)})), std::invalid_argument);
  EXPECT_THROW(make_controller(settings_with({term("nonsense", 1.0)})), std::invalid_argument);
  try {
    qc::Controller c(
        e.model(), e.make_task(), qc::WeightingMatrix(e.model(), qc::Weighting::kPaper),
        [] { return solvers::make("pinv"); }, settings_with({}, 2));
    FAIL() << "pinv accepted";
  } catch (const std::invalid_argument& ex) {
    EXPECT_NE(std::string(ex.what()).find("'pinv' has none"), std::string::npos) << ex.what();
  }
}

}  // namespace
}  // namespace quatasc
