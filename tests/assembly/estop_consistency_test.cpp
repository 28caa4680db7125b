// The e-stop task files (the IRB140's and the Panda's) against the two other data files each
// depends on: its nominal frames must be the scene's nominal ones (the controller's model of
// the world), its start pose must put the tilted button over the hole whatever the case
// error the scene can draw, and its start and final poses must be reachable by its robot
// within the joint limits. The Panda task is the IRB140 task but for the robot.

#include <quatasc/assembly/task_file.hpp>
#include <quatasc/geometry/quaternion.hpp>
#include <quatasc/robot/robot_model.hpp>
#include <quatasc/robot/urdf.hpp>
#include <quatasc/sim/scene_config.hpp>

#include "support/random.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

namespace qa = quatasc::assembly;

namespace {

constexpr double kDeg = M_PI / 180.0;

qa::TaskSpec load_task(const std::string& file) {
  return qa::load_task_file(std::string(QUATASC_TEST_DATA_DIR) + "/tasks/" + file);
}

// Every test below runs on both task files.
class EstopConsistency : public ::testing::TestWithParam<const char*> {
 protected:
  qa::TaskSpec estop() const { return load_task(GetParam()); }
};

const qa::StateSpec& state(const qa::TaskSpec& t, const std::string& name) {
  return t.states.at(static_cast<std::size_t>(t.find_state(name)));
}

// Pose of o2 in the world for translations `values` (by coordinate name) and the
// orientation coordinate Q, composed from the spec's primitives.
Eigen::Isometry3d chain_pose(const qa::TaskSpec& t, const std::map<std::string, double>& values,
                             const Eigen::Quaterniond& Q) {
  Eigen::Isometry3d X = t.X_W_o1.isometry();
  for (const auto* segment : {&t.chain.o1_f1, &t.chain.f1_f2, &t.chain.f2_o2}) {
    for (const qa::PrimitiveSpec& p : *segment) {
      switch (p.kind) {
        case quatasc::chain::ElementKind::kFixed: X = X * p.pose.isometry(); break;
        case quatasc::chain::ElementKind::kTranslation: X.translate(values.at(p.name) * p.axis); break;
        case quatasc::chain::ElementKind::kRotation: X.rotate(Eigen::AngleAxisd(values.at(p.name), p.axis)); break;
        case quatasc::chain::ElementKind::kQuaternion:
        case quatasc::chain::ElementKind::kEuler: X.rotate(Q); break;
      }
    }
  }
  return X;
}

// Damped least squares on the 6-D flange pose from seeded random starts; the first
// solution within the joint limits shrunk by `margin` is returned.
bool solve_ik(const quatasc::robot::RobotModel& robot, const Eigen::Isometry3d& X_B_F, double margin,
              Eigen::VectorXd& q_out) {
  quatasc::test::Random random(7);
  const Eigen::VectorXd lo = robot.lower_limits().array() + margin, hi = robot.upper_limits().array() - margin;
  quatasc::robot::RobotData data(robot);
  for (int start = 0; start < 200; ++start) {
    Eigen::VectorXd q(robot.dof());
    for (int i = 0; i < robot.dof(); ++i) q[i] = random.uniform(std::max(lo[i], -M_PI), std::min(hi[i], M_PI));
    for (int it = 0; it < 300; ++it) {
      quatasc::robot::jacobian_into(robot, data, q);
      quatasc::Vector6d e;
      e.head<3>() = X_B_F.translation() - data.X_base_tip.translation();
      e.tail<3>() = quatasc::geometry::rotation_log(X_B_F.linear() * data.X_base_tip.linear().transpose());
      if (e.norm() < 1e-10) break;
      const Eigen::MatrixXd J = data.J;
      const Eigen::Matrix<double, 6, 6> JJt = J * J.transpose() + 1e-4 * Eigen::Matrix<double, 6, 6>::Identity();
      Eigen::VectorXd dq = J.transpose() * JJt.ldlt().solve(e);
      if (dq.norm() > 0.3) dq *= 0.3 / dq.norm();
      q += dq;
    }
    const Eigen::Isometry3d X = quatasc::robot::forward_kinematics(robot, q);
    const bool closed = (X.translation() - X_B_F.translation()).norm() < 1e-8 &&
                        quatasc::geometry::rotation_log(X_B_F.linear() * X.linear().transpose()).norm() < 1e-8;
    if (closed && (q.array() >= lo.array()).all() && (q.array() <= hi.array()).all()) {
      q_out = q;
      return true;
    }
  }
  return false;
}

}  // namespace

TEST_P(EstopConsistency, NominalFramesAreTheScenesNominalFrames) {
  const qa::TaskSpec t = estop();  // also checks that the URDF and scene files exist
  const quatasc::sim::SceneConfig scene = quatasc::sim::load_scene(t.scene);
  EXPECT_TRUE(t.X_W_o1.isometry().isApprox(scene.casing.X_W_C_nominal, 1e-12));
  ASSERT_EQ(t.chain.o1_f1.size(), 1u);
  Eigen::Isometry3d X_C_H = Eigen::Isometry3d::Identity();
  X_C_H.translation().head<2>() = scene.casing.hole_center;
  EXPECT_TRUE(t.chain.o1_f1[0].pose.isometry().isApprox(X_C_H, 1e-12));
  EXPECT_TRUE(t.X_F_o2.isometry().isApprox(scene.sensor.X_F_S, 1e-12));
  ASSERT_EQ(t.chain.f2_o2.size(), 1u);
  EXPECT_TRUE(t.chain.f2_o2[0].pose.isometry().inverse().isApprox(scene.gripper.X_G_T_nominal, 1e-12));
  EXPECT_DOUBLE_EQ(t.control.period, scene.simulation.control_period);
  EXPECT_TRUE(scene.X_W_B.isApprox(Eigen::Isometry3d::Identity()));  // robot base = world here
}

TEST_P(EstopConsistency, TiltedButtonStartsOverTheHoleForEveryCaseError) {
  const qa::TaskSpec t = estop();
  const quatasc::sim::SceneConfig scene = quatasc::sim::load_scene(t.scene);
  const qa::StateSpec& start = state(t, "go_to_start");
  const auto ref = [&](const char* output) {
    for (const qa::OutputModeSpec& m : start.outputs)
      if (m.output == output) return m.reference;
    return std::nan("");
  };
  const Eigen::Vector3d p_tip(ref("x"), ref("y"), ref("z"));
  const Eigen::Matrix3d R = start.orientation->value.quaternion.toRotationMatrix();
  // The lowest point of the end-face rim, in f1 (z_f1 out of the hole, top face at z = 0).
  const double r = scene.button.body_diameter / 2;
  Eigen::Vector3d lowest = p_tip;
  for (int k = 0; k < 3600; ++k) {
    const double a = k * 2 * M_PI / 3600;
    const Eigen::Vector3d p = p_tip + r * (std::cos(a) * R.col(0) + std::sin(a) * R.col(1));
    if (p.z() < lowest.z()) lowest = p;
  }
  // Rotation about x by 36°: the lowest rim point is r cos 36° to −y and r sin 36° below the tip.
  EXPECT_NEAR(lowest.y(), p_tip.y() - r * std::cos(36 * kDeg), 1e-5);
  EXPECT_NEAR(p_tip.z() - lowest.z(), r * std::sin(36 * kDeg), 1e-6);
  // It clears the case at the start and lands inside the hole for the largest case error
  // (x, y at their half ranges; the yaw about C's origin moves the off-centre hole too).
  EXPECT_GT(lowest.z(), 0.005);
  const double yaw = scene.uncertainty.case_yaw;
  const double hole_shift = scene.uncertainty.case_xy.norm() + scene.casing.hole_center.norm() * yaw;
  EXPECT_LT(lowest.head<2>().norm() + hole_shift, scene.casing.hole_diameter / 2);
  // Nominally it lands where the centring captures the hole (measured, see the task file):
  // 7.4 mm from the centre, 2.4 mm from where (under ~5 mm) the far rim may hold it.
  EXPECT_GT(lowest.head<2>().norm(), 0.007);
  EXPECT_LT(lowest.head<2>().norm(), 0.008);
  // The release guard of state 5 is within 1 mm of full insertion (the body length).
  // The guard is all: [output z below …, time_in_state …]: success only when inserted.
  const qa::ConditionSpec& when = state(t, "align").guards[0].when;
  ASSERT_EQ(when.kind, qa::ConditionKind::kAll);
  ASSERT_FALSE(when.children.empty());
  const qa::ConditionSpec& deep = when.children[0];
  ASSERT_EQ(deep.kind, qa::ConditionKind::kOutput);
  EXPECT_LT(-deep.threshold, scene.button.body_length);
  EXPECT_GT(-deep.threshold, scene.button.body_length - 0.001 - 1e-12);
}

TEST_P(EstopConsistency, StartAndInsertedPosesAreReachable) {
  const qa::TaskSpec t = estop();
  const quatasc::robot::RobotModel robot = quatasc::robot::load_urdf(t.robot.urdf, t.robot.base_link, t.robot.tip_link);
  ASSERT_EQ(robot.dof(), static_cast<int>(t.control.weighting.diagonal.size()));
  const qa::StateSpec& start = state(t, "go_to_start");
  const Eigen::Quaterniond Q_start = start.orientation->value.quaternion;
  const Eigen::Quaterniond Q_up = state(t, "reorient").orientation->value.quaternion;
  struct Pose {
    const char* name;
    double x, y, z;
    Eigen::Quaterniond Q;
  };
  const Pose poses[] = {{"start", 0.0, 0.0015, 0.015, Q_start},
                        {"upright at the hole", 0.0, 0.0, 0.0, Q_up},
                        {"fully inserted", 0.0, 0.0, -0.020, Q_up},
                        {"released, 30 mm up", 0.0, 0.0, 0.030, Q_up}};
  for (const Pose& p : poses) {
    // ψ, the rotation about the button axis, is free: the pose is reachable if some ψ is.
    bool reachable = false;
    for (int k = 0; k < 12 && !reachable; ++k) {
      const Eigen::Quaterniond Q = p.Q * Eigen::Quaterniond(Eigen::AngleAxisd(k * 30 * kDeg, Eigen::Vector3d::UnitZ()));
      const Eigen::Isometry3d X_W_o2 = chain_pose(t, {{"x", p.x}, {"y", p.y}, {"z", p.z}}, Q);
      const Eigen::Isometry3d X_W_F = X_W_o2 * t.X_F_o2.isometry().inverse();
      Eigen::VectorXd q;
      reachable = solve_ik(robot, X_W_F, t.limits.joint_margin, q);
    }
    EXPECT_TRUE(reachable) << p.name;
  }
}

TEST_P(EstopConsistency, InitialConfigurationIsAboveTheStartPose) {
  const qa::TaskSpec t = estop();
  const quatasc::robot::RobotModel robot = quatasc::robot::load_urdf(t.robot.urdf, t.robot.base_link, t.robot.tip_link);
  const Eigen::VectorXd& q0 = t.robot.initial_q;
  ASSERT_EQ(q0.size(), robot.dof());
  EXPECT_TRUE((q0.array() > robot.lower_limits().array() + t.limits.joint_margin).all());
  EXPECT_TRUE((q0.array() < robot.upper_limits().array() - t.limits.joint_margin).all());
  // The button tip in f1 at q0, through the nominal grasp.
  const Eigen::Isometry3d X_W_f1 = t.X_W_o1.isometry() * t.chain.o1_f1[0].pose.isometry();
  const Eigen::Isometry3d X_f1_f2 = X_W_f1.inverse() * quatasc::robot::forward_kinematics(robot, q0) *
                                    t.X_F_o2.isometry() * t.chain.f2_o2[0].pose.isometry().inverse();
  const Eigen::Vector3d p_start(0.0, 0.0015, 0.015);
  // Well above the start pose (the tilted button's lowest point, 6.5 mm below the tip,
  // stays clear of the case on the way down) and a short approach from it.
  EXPECT_GT(X_f1_f2.translation().z(), p_start.z() + 0.1);
  EXPECT_LT((X_f1_f2.translation() - p_start).norm(), 0.2);
  // Upright: the button axis is vertical at q0.
  EXPECT_NEAR(X_f1_f2.linear().col(2).z(), 1.0, 1e-9);
}

INSTANTIATE_TEST_SUITE_P(Tasks, EstopConsistency,
                         ::testing::Values("estop_insertion.yaml", "estop_insertion_panda.yaml"),
                         [](const ::testing::TestParamInfo<const char*>& info) {
                           return std::string(info.param) == "estop_insertion.yaml" ? "Irb140" : "Panda";
                         });

TEST(EstopTasks, Irb140StartsWithTheToolDownByJoint5) {
  const qa::TaskSpec t = load_task("estop_insertion.yaml");
  ASSERT_EQ(t.robot.initial_q.size(), 6);
  EXPECT_NEAR(t.robot.initial_q[4], 50 * kDeg, 1e-15);
}

// The Panda task differs from the IRB140's only in its robot, scene file and weighting: the
// same frames, chain, outputs, gains, states and guards, so the two runs compare robots.
TEST(EstopTasks, PandaTaskIsTheIrb140TaskButTheRobot) {
  const qa::TaskSpec irb = load_task("estop_insertion.yaml");
  const qa::TaskSpec panda = load_task("estop_insertion_panda.yaml");
  const quatasc::robot::RobotModel robot =
      quatasc::robot::load_urdf(panda.robot.urdf, panda.robot.base_link, panda.robot.tip_link);
  EXPECT_EQ(robot.name, "franka_panda");
  EXPECT_EQ(robot.dof(), 7);
  EXPECT_EQ(panda.robot.initial_q.size(), 7);
  EXPECT_EQ(panda.control.weighting.diagonal, (std::vector<double>{10, 10, 10, 10, 1, 1, 1}));
  EXPECT_TRUE(panda.X_W_o1.isometry().isApprox(irb.X_W_o1.isometry(), 0.0));
  EXPECT_TRUE(panda.X_F_o2.isometry().isApprox(irb.X_F_o2.isometry(), 0.0));
  EXPECT_EQ(panda.control.period, irb.control.period);
  EXPECT_EQ(panda.control.solver, irb.control.solver);
  EXPECT_EQ(panda.limits.force, irb.limits.force);
  EXPECT_EQ(panda.limits.torque, irb.limits.torque);
  EXPECT_EQ(panda.limits.joint_margin, irb.limits.joint_margin);
  ASSERT_EQ(panda.states.size(), irb.states.size());
  for (std::size_t i = 0; i < irb.states.size(); ++i) {
    const qa::StateSpec& a = irb.states[i];
    const qa::StateSpec& b = panda.states[i];
    EXPECT_EQ(b.name, a.name);
    EXPECT_EQ(b.timeout, a.timeout) << a.name;
    ASSERT_EQ(b.outputs.size(), a.outputs.size()) << a.name;
    for (std::size_t k = 0; k < a.outputs.size(); ++k) {
      const qa::OutputModeSpec& ma = a.outputs[k];
      const qa::OutputModeSpec& mb = b.outputs[k];
      EXPECT_EQ(mb.output, ma.output) << a.name;
      EXPECT_EQ(mb.mode, ma.mode) << a.name << " " << ma.output;
      EXPECT_EQ(mb.reference, ma.reference) << a.name << " " << ma.output;
      EXPECT_EQ(mb.hold, ma.hold) << a.name << " " << ma.output;
      EXPECT_EQ(mb.gain, ma.gain) << a.name << " " << ma.output;
      EXPECT_EQ(mb.limit, ma.limit) << a.name << " " << ma.output;
    }
    ASSERT_EQ(b.guards.size(), a.guards.size()) << a.name;
    for (std::size_t g = 0; g < a.guards.size(); ++g) {
      EXPECT_EQ(b.guards[g].next, a.guards[g].next) << a.name;
      EXPECT_EQ(b.guards[g].when.kind, a.guards[g].when.kind) << a.name;
      EXPECT_EQ(b.guards[g].when.threshold, a.guards[g].when.threshold) << a.name;
      EXPECT_EQ(b.guards[g].when.children.size(), a.guards[g].when.children.size()) << a.name;
    }
  }
  // The scenes: the same case, hole, button, grasp and sensor; the servo has seven limits.
  const quatasc::sim::SceneConfig si = quatasc::sim::load_scene(irb.scene);
  const quatasc::sim::SceneConfig sp = quatasc::sim::load_scene(panda.scene);
  EXPECT_TRUE(sp.casing.X_W_C_nominal.isApprox(si.casing.X_W_C_nominal, 0.0));
  EXPECT_EQ(sp.casing.hole_center, si.casing.hole_center);
  EXPECT_EQ(sp.casing.hole_diameter, si.casing.hole_diameter);
  EXPECT_EQ(sp.button.body_diameter, si.button.body_diameter);
  EXPECT_EQ(sp.button.body_length, si.button.body_length);
  EXPECT_TRUE(sp.gripper.X_G_T_nominal.isApprox(si.gripper.X_G_T_nominal, 0.0));
  EXPECT_TRUE(sp.sensor.X_F_S.isApprox(si.sensor.X_F_S, 0.0));
  EXPECT_EQ(sp.servo.acceleration_limits.size(), 7);
}
