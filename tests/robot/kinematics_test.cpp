// Forward kinematics against the DH table of docs/robots.md#robots-irb140, and the geometric Jacobian against
// central finite differences of the forward kinematics (rotations through the log map).

#include "robot_test_util.hpp"
#include "support/random.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iomanip>
#include <sstream>

namespace quatasc::robot {
namespace {

using test::central_difference_twist;

Eigen::VectorXd random_configuration(const RobotModel& model, quatasc::test::Random& random) {
  Eigen::VectorXd q(model.dof());
  for (int i = 0; i < model.dof(); ++i) {
    const Joint& j = model.joints[static_cast<std::size_t>(i)];
    const double lo = j.type == JointType::kContinuous ? -M_PI : j.lower;
    const double hi = j.type == JointType::kContinuous ? M_PI : j.upper;
    q[i] = random.uniform(lo, hi);
  }
  return q;
}

// Column i of the Jacobian at a point fixed to the tip body (given in the base frame at q).
Vector6d fd_column(const RobotModel& model, const Eigen::VectorXd& q, int i, const Eigen::Vector3d& p_base_point) {
  const double h = 1e-6;
  const Eigen::Isometry3d X_tip = forward_kinematics(model, q);
  const Eigen::Vector3d p_tip_point = X_tip.inverse() * p_base_point;  // body-fixed
  Eigen::VectorXd q_minus = q, q_plus = q;
  q_minus[i] -= h;
  q_plus[i] += h;
  // Frames at the point, moving with the tip: same rotation, origin at the point.
  Eigen::Isometry3d X_minus = forward_kinematics(model, q_minus);
  Eigen::Isometry3d X_plus = forward_kinematics(model, q_plus);
  X_minus.translation() = X_minus * p_tip_point;
  X_plus.translation() = X_plus * p_tip_point;
  return central_difference_twist(X_minus, X_plus, h);
}

void expect_jacobian_matches_fd(const RobotModel& model, std::uint64_t seed, bool at_point) {
  quatasc::test::Random random(seed);
  RobotData data(model);
  double worst = 0.0;
  for (int sample = 0; sample < 100; ++sample) {
    const Eigen::VectorXd q = random_configuration(model, random);
    Eigen::Vector3d p = forward_kinematics(model, q).translation();
    if (at_point) {
      p += Eigen::Vector3d(random.uniform(-0.3, 0.3), random.uniform(-0.3, 0.3), random.uniform(-0.3, 0.3));
      jacobian_at_point_into(model, data, q, p);
    } else {
      jacobian_into(model, data, q);
      const Matrix6Xd J = jacobian(model, q);
      ASSERT_LT((J - data.J).cwiseAbs().maxCoeff(), 1e-15);
    }
    for (int i = 0; i < model.dof(); ++i) {
      const Vector6d fd = fd_column(model, q, i, p);
      const double error = (data.J.col(i) - fd).cwiseAbs().maxCoeff();
      worst = std::max(worst, error);
      ASSERT_LT(error, 1e-6) << "sample " << sample << " joint " << i << "\nJ   " << data.J.col(i).transpose()
                             << "\nfd  " << fd.transpose();
    }
  }
  std::ostringstream text;
  text << std::scientific << std::setprecision(2) << worst;
  ::testing::Test::RecordProperty("worst_abs_error", text.str());
}

TEST(Jacobian, Irb140AtTipMatchesFiniteDifferences) { expect_jacobian_matches_fd(test::load_irb140(), 1, false); }
TEST(Jacobian, Irb140AtPointMatchesFiniteDifferences) { expect_jacobian_matches_fd(test::load_irb140(), 2, true); }
TEST(Jacobian, PandaAtTipMatchesFiniteDifferences) { expect_jacobian_matches_fd(test::load_panda(), 6, false); }
TEST(Jacobian, SevenDofAtTipMatchesFiniteDifferences) { expect_jacobian_matches_fd(test::load_seven_dof(), 3, false); }
TEST(Jacobian, SevenDofAtPointMatchesFiniteDifferences) { expect_jacobian_matches_fd(test::load_seven_dof(), 4, true); }

TEST(Jacobian, PrismaticColumnIsTheAxisWithNoRotation) {
  const RobotModel model = test::load_seven_dof();
  ASSERT_EQ(model.joints[2].type, JointType::kPrismatic);
  const Eigen::VectorXd q = Eigen::VectorXd::Constant(7, 0.3);
  RobotData data(model);
  jacobian_into(model, data, q);
  EXPECT_NEAR(data.J.col(2).head<3>().norm(), 1.0, 1e-12);
  EXPECT_LT(data.J.col(2).tail<3>().norm(), 1e-15);
  EXPECT_NEAR((data.J.col(2).head<3>() - data.X_base_joint[2].linear() * Eigen::Vector3d::UnitX()).norm(), 0.0, 1e-12);
}

// Standard DH: T_i = Rz(θ_i) Tz(d_i) Tx(a_i) Rx(α_i), θ_i = q_i + offset_i.
Eigen::Isometry3d dh(double theta, double d, double a, double alpha) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.rotate(Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ()));
  T.translate(Eigen::Vector3d(0, 0, d));
  T.translate(Eigen::Vector3d(a, 0, 0));
  T.rotate(Eigen::AngleAxisd(alpha, Eigen::Vector3d::UnitX()));
  return T;
}

// The DH table of docs/robots.md#robots-irb140 with the joint offsets that make it agree with the URDF:
// θ = q + (0, −π/2, π, 0, 0, 0) — at q = 0 the URDF's upper arm stands vertical, the DH
// zero has it along x1; θ3 = q3 + π because DH z3 points along the forearm (+x0) — and
// every joint turns the same way (no sign flips). The DH frame 6 differs from tool0 by
// Rx(−π/2) (tool0 is the frame before the last α6 = π/2 twist).
Eigen::Isometry3d irb140_dh(const Eigen::VectorXd& q) {
  const double d[6] = {0.352, 0, 0, 0.380, 0, 0.065};
  const double a[6] = {0.070, 0.360, 0, 0, 0, 0};
  const double alpha[6] = {-M_PI / 2, 0, M_PI / 2, -M_PI / 2, M_PI / 2, M_PI / 2};
  const double offset[6] = {0, -M_PI / 2, M_PI, 0, 0, 0};
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 6; ++i) T = T * dh(q[i] + offset[i], d[i], a[i], alpha[i]);
  return T * Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitX());
}

TEST(ForwardKinematics, Irb140MatchesDhTable) {
  const RobotModel model = test::load_irb140();
  ASSERT_EQ(model.dof(), 6);
  quatasc::test::Random random(5);
  for (int sample = 0; sample < 200; ++sample) {
    const Eigen::VectorXd q = random_configuration(model, random);
    const Eigen::Isometry3d X_urdf = forward_kinematics(model, q);
    const Eigen::Isometry3d X_dh = irb140_dh(q);
    ASSERT_LT((X_urdf.translation() - X_dh.translation()).norm(), 1e-12) << "q = " << q.transpose();
    ASSERT_LT((X_urdf.linear() - X_dh.linear()).cwiseAbs().maxCoeff(), 1e-12) << "q = " << q.transpose();
  }
}

TEST(ForwardKinematics, Irb140ZeroPoseIsTheDrawingPose) {
  // At q = 0: flange 0.070 + 0.380 + 0.065 = 0.515 m in front, 0.104 + 0.248 + 0.360 =
  // 0.712 m high; tool0's z along +x of the base.
  const RobotModel model = test::load_irb140();
  const Eigen::Isometry3d X = forward_kinematics(model, Eigen::VectorXd::Zero(6));
  EXPECT_NEAR((X.translation() - Eigen::Vector3d(0.515, 0, 0.712)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((X.linear().col(2) - Eigen::Vector3d::UnitX()).norm(), 0.0, 1e-12);
  EXPECT_NEAR((X.linear().col(0) - Eigen::Vector3d(0, 0, -1)).norm(), 0.0, 1e-12);
}

TEST(ForwardKinematics, LinkPosesChainToTheTip) {
  const RobotModel model = test::load_seven_dof();
  const Eigen::VectorXd q = (Eigen::VectorXd(7) << 0.1, -0.2, 0.05, 1.0, 0.4, -0.7, 2.0).finished();
  const std::vector<Eigen::Isometry3d> poses = link_poses(model, q);
  ASSERT_EQ(poses.size(), 7u);
  const Eigen::Isometry3d X_tip = poses.back() * model.X_last_tip;
  EXPECT_LT((X_tip.matrix() - forward_kinematics(model, q).matrix()).cwiseAbs().maxCoeff(), 1e-15);
  // The prismatic joint (index 2) slides its body along its axis, not rotating it.
  Eigen::VectorXd q2 = q;
  q2[2] += 0.1;
  const std::vector<Eigen::Isometry3d> poses2 = link_poses(model, q2);
  const Eigen::Vector3d axis_base = poses[2].linear() * model.joints[2].axis;
  EXPECT_NEAR((poses2[2].translation() - poses[2].translation() - 0.1 * axis_base).norm(), 0.0, 1e-14);
  EXPECT_LT((poses2[2].linear() - poses[2].linear()).cwiseAbs().maxCoeff(), 1e-15);
}

}  // namespace
}  // namespace quatasc::robot
