// Joint-space inertia matrix: symmetric positive definite, and ½ q̇ᵀ M(q) q̇ equal to the
// kinetic energy summed over the links from their twists. The twists come from central
// finite differences of the link poses along q̇ — a code path independent of the
// composite-rigid-body algorithm under test.

#include "robot_test_util.hpp"
#include "support/random.hpp"

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

namespace quatasc::robot {
namespace {

double kinetic_energy_from_link_twists(const RobotModel& model, const Eigen::VectorXd& q, const Eigen::VectorXd& qdot) {
  const double h = 1e-6;
  const std::vector<Eigen::Isometry3d> X0 = link_poses(model, q);
  const std::vector<Eigen::Isometry3d> Xm = link_poses(model, q - h * qdot);
  const std::vector<Eigen::Isometry3d> Xp = link_poses(model, q + h * qdot);
  double energy = 0.0;
  for (std::size_t k = 0; k < model.joints.size(); ++k) {
    const Inertial& body = model.joints[k].body;
    // Twist of a frame at the body's com, moving with the body.
    Eigen::Isometry3d Cm = Xm[k], Cp = Xp[k];
    Cm.translation() = Xm[k] * body.com;
    Cp.translation() = Xp[k] * body.com;
    const Vector6d V = test::central_difference_twist(Cm, Cp, h);
    const Eigen::Matrix3d I_base = X0[k].linear() * body.inertia * X0[k].linear().transpose();
    energy += 0.5 * body.mass * V.head<3>().squaredNorm() + 0.5 * V.tail<3>().dot(I_base * V.tail<3>());
  }
  return energy;
}

void expect_inertia_matches_energy(const RobotModel& model, std::uint64_t seed) {
  quatasc::test::Random random(seed);
  RobotData data(model);
  for (int sample = 0; sample < 100; ++sample) {
    const Eigen::VectorXd q = random.uniform_vector(model.dof(), -2.0, 2.0);
    const Eigen::VectorXd qdot = random.uniform_vector(model.dof(), -1.5, 1.5);
    inertia_matrix_into(model, data, q);
    const Eigen::MatrixXd& M = data.M;
    ASSERT_LT((M - M.transpose()).cwiseAbs().maxCoeff(), 1e-15);
    const double lambda_min = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(M).eigenvalues().minCoeff();
    ASSERT_GT(lambda_min, 1e-6) << "q = " << q.transpose();
    const double e_matrix = 0.5 * qdot.dot(M * qdot);
    const double e_links = kinetic_energy_from_link_twists(model, q, qdot);
    ASSERT_NEAR(e_matrix, e_links, 1e-7 * std::max(1.0, e_links)) << "q = " << q.transpose();
    ASSERT_GT(e_matrix, 0.0);
  }
  const Eigen::VectorXd q = Eigen::VectorXd::Constant(model.dof(), 0.2);
  inertia_matrix_into(model, data, q);
  EXPECT_LT((inertia_matrix(model, q) - data.M).cwiseAbs().maxCoeff(), 1e-15);
  // From the kinematics of a Jacobian call (the controller's path, no second FK): the
  // same matrix bit for bit.
  RobotData kinematics(model);
  jacobian_into(model, kinematics, q);
  Matrix6Xd scratch(6, model.dof());
  Eigen::MatrixXd M(model.dof(), model.dof());
  inertia_matrix_from_kinematics_into(model, kinematics, scratch, M);
  EXPECT_EQ((M - data.M).cwiseAbs().maxCoeff(), 0.0);
}

TEST(InertiaMatrix, Irb140SymmetricPositiveDefiniteAndMatchesKineticEnergy) {
  expect_inertia_matches_energy(test::load_irb140(), 11);
}
TEST(InertiaMatrix, PandaSymmetricPositiveDefiniteAndMatchesKineticEnergy) {
  expect_inertia_matches_energy(test::load_panda(), 13);
}
TEST(InertiaMatrix, SevenDofSymmetricPositiveDefiniteAndMatchesKineticEnergy) {
  expect_inertia_matches_energy(test::load_seven_dof(), 12);
}

// A single body on a revolute joint: M = I_axis + m r² (parallel axis), by hand.
TEST(InertiaMatrix, PendulumByHand) {
  RobotModel model;
  Joint j;
  j.name = "pivot";
  j.axis = Eigen::Vector3d::UnitZ();
  j.body.mass = 2.0;
  j.body.com = Eigen::Vector3d(0.5, 0, 0);
  j.body.inertia = Eigen::Vector3d(0.01, 0.02, 0.03).asDiagonal();
  model.joints.push_back(j);
  EXPECT_NEAR(inertia_matrix(model, Eigen::VectorXd::Constant(1, 0.7))(0, 0), 0.03 + 2.0 * 0.25, 1e-15);
  model.joints[0].type = JointType::kPrismatic;
  model.joints[0].axis = Eigen::Vector3d::UnitX();
  EXPECT_NEAR(inertia_matrix(model, Eigen::VectorXd::Constant(1, 0.7))(0, 0), 2.0, 1e-15);
}

}  // namespace
}  // namespace quatasc::robot
