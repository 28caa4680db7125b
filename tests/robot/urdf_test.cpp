// URDF loading: structure, limits and inertials of the test robots, fixed-joint folding,
// mass merging, and every UrdfError case (the message names the file and the element).

#include "robot_test_util.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

namespace quatasc::robot {
namespace {

constexpr double kDeg = M_PI / 180.0;

TEST(UrdfLoader, Irb140StructureAndLimits) {
  const RobotModel model = test::load_irb140();
  EXPECT_EQ(model.name, "abb_irb140");
  EXPECT_EQ(model.base_link, "base_link");
  EXPECT_EQ(model.tip_link, "tool0");
  EXPECT_EQ(model.source_file, test::irb140_path());
  ASSERT_EQ(model.dof(), 6);
  const double lower_deg[6] = {-180, -90, -230, -200, -115, -400};
  const double upper_deg[6] = {180, 110, 50, 200, 115, 400};
  const double speed_deg[6] = {200, 200, 260, 360, 360, 450};
  const double effort[6] = {450, 450, 150, 16, 16, 8};
  const Eigen::Vector3d axes[6] = {Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitY(),
                                   Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitX()};
  for (int i = 0; i < 6; ++i) {
    const Joint& j = model.joints[static_cast<std::size_t>(i)];
    EXPECT_EQ(j.name, "joint_" + std::to_string(i + 1));
    EXPECT_EQ(j.type, JointType::kRevolute);
    EXPECT_NEAR((j.axis - axes[i]).norm(), 0.0, 1e-15) << j.name;
    EXPECT_NEAR(model.lower_limits()[i], lower_deg[i] * kDeg, 1e-12) << j.name;
    EXPECT_NEAR(model.upper_limits()[i], upper_deg[i] * kDeg, 1e-12) << j.name;
    EXPECT_NEAR(model.velocity_limits()[i], speed_deg[i] * kDeg, 1e-12) << j.name;
    EXPECT_DOUBLE_EQ(model.effort_limits()[i], effort[i]) << j.name;
  }
  EXPECT_NEAR((model.joints[1].X_parent_joint.translation() - Eigen::Vector3d(0.070, 0, 0.248)).norm(), 0, 1e-15);
  // tool0 = link_6 rotated +90° about y, folded into X_last_tip.
  const Eigen::Matrix3d Ry = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  EXPECT_LT((model.X_last_tip.linear() - Ry).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT(model.X_last_tip.translation().norm(), 1e-15);
  // Inertials: 98 kg in total, base 27 kg, link_3 18 kg with its com 0.05 m along x.
  double total = model.base_body.mass;
  for (const Joint& j : model.joints) total += j.body.mass;
  EXPECT_NEAR(total, 98.0, 1e-12);
  EXPECT_DOUBLE_EQ(model.base_body.mass, 27.0);
  EXPECT_DOUBLE_EQ(model.joints[2].body.mass, 18.0);
  EXPECT_NEAR((model.joints[2].body.com - Eigen::Vector3d(0.05, 0, 0)).norm(), 0, 1e-15);
  EXPECT_DOUBLE_EQ(model.joints[2].body.inertia(0, 0), 0.0675);
}

TEST(UrdfLoader, SevenDofJointTypesAxesAndFolding) {
  const RobotModel model = test::load_seven_dof();
  ASSERT_EQ(model.dof(), 7);
  const JointType types[7] = {JointType::kRevolute, JointType::kRevolute, JointType::kPrismatic, JointType::kContinuous,
                              JointType::kRevolute, JointType::kRevolute, JointType::kRevolute};
  for (int i = 0; i < 7; ++i) {
    EXPECT_EQ(model.joints[static_cast<std::size_t>(i)].name, "j" + std::to_string(i + 1));
    EXPECT_EQ(model.joints[static_cast<std::size_t>(i)].type, types[i]);
    EXPECT_NEAR(model.joints[static_cast<std::size_t>(i)].axis.norm(), 1.0, 1e-15);
  }
  // axis "0 2 2" is normalised; "1 1 0" likewise.
  EXPECT_NEAR((model.joints[1].axis - Eigen::Vector3d(0, 1, 1) / std::sqrt(2.0)).norm(), 0, 1e-15);
  EXPECT_NEAR((model.joints[3].axis - Eigen::Vector3d(1, 1, 0) / std::sqrt(2.0)).norm(), 0, 1e-15);
  // The continuous joint has no position limits but keeps its velocity and effort limits.
  EXPECT_GT(model.joints[3].upper, 1e299);
  EXPECT_LT(model.joints[3].lower, -1e299);
  EXPECT_DOUBLE_EQ(model.joints[3].velocity_limit, 3.0);
  EXPECT_DOUBLE_EQ(model.joints[3].effort_limit, 30.0);
  EXPECT_DOUBLE_EQ(model.joints[2].lower, -0.1);
  EXPECT_DOUBLE_EQ(model.joints[2].upper, 0.25);
  EXPECT_DOUBLE_EQ(model.joints[2].velocity_limit, 0.5);

  // j1's origin has the fixed world -> pedestal joint folded in front of it.
  const auto rpy = [](double r, double p, double y) {
    return Eigen::Matrix3d(Eigen::AngleAxisd(y, Eigen::Vector3d::UnitZ()) *
                           Eigen::AngleAxisd(p, Eigen::Vector3d::UnitY()) *
                           Eigen::AngleAxisd(r, Eigen::Vector3d::UnitX()));
  };
  Eigen::Isometry3d X_world_pedestal = Eigen::Isometry3d::Identity();
  X_world_pedestal.linear() = rpy(0.05, -0.1, 0.8);
  X_world_pedestal.translation() = Eigen::Vector3d(0.1, -0.2, 0.05);
  Eigen::Isometry3d X_pedestal_l1 = Eigen::Isometry3d::Identity();
  X_pedestal_l1.linear() = rpy(0, 0, 0.3);
  X_pedestal_l1.translation() = Eigen::Vector3d(0, 0, 0.2);
  EXPECT_LT(
      ((X_world_pedestal * X_pedestal_l1).matrix() - model.joints[0].X_parent_joint.matrix()).cwiseAbs().maxCoeff(),
      1e-15);

  // Mass: every link's mass lands in some body; the finger (moving, off the chain) and the
  // sensor (fixed to l7) join j7's body; l2_bracket joins j2's body.
  double total = model.base_body.mass;
  for (const Joint& j : model.joints) total += j.body.mass;
  EXPECT_NEAR(total, 5 + 4 + 3 + 0.7 + 2 + 1.5 + 1.0 + 0.8 + 0.4 + 0.3 + 0.1, 1e-12);
  EXPECT_DOUBLE_EQ(model.base_body.mass, 5.0);
  EXPECT_NEAR(model.joints[1].body.mass, 3.7, 1e-12);
  EXPECT_NEAR(model.joints[6].body.mass, 0.8, 1e-12);
}

// Two point-like bodies folded into one by a fixed joint: com and inertia by hand.
TEST(UrdfLoader, FixedChildInertialMergedWithParallelAxisTheorem) {
  const std::string xml = R"(<robot name="m">
    <link name="a"/>
    <link name="b"><inertial><origin xyz="0 0 0"/><mass value="1"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.2" iyz="0" izz="0.3"/></inertial></link>
    <link name="c"><inertial><origin xyz="0 0 0" rpy="0 0 1.5707963267948966"/><mass value="3"/>
      <inertia ixx="0.4" ixy="0" ixz="0" iyy="0.5" iyz="0" izz="0.6"/></inertial></link>
    <joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
      <limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
    <joint name="f" type="fixed"><parent link="b"/><child link="c"/><origin xyz="0.4 0 0"/></joint>
  </robot>)";
  const RobotModel model = load_urdf_string(xml, "a", "c", "merge.urdf");
  ASSERT_EQ(model.dof(), 1);
  const Inertial& body = model.joints[0].body;
  EXPECT_DOUBLE_EQ(body.mass, 4.0);
  EXPECT_NEAR((body.com - Eigen::Vector3d(0.3, 0, 0)).norm(), 0, 1e-15);
  // c's inertia turned 90° about z: diag(0.5, 0.4, 0.6). Parallel axis: b at −0.3, c at
  // +0.1 along x add m d² = 1·0.09 + 3·0.01 = 0.12 to iyy and izz.
  Eigen::Matrix3d expected = Eigen::Vector3d(0.1 + 0.5, 0.2 + 0.4 + 0.12, 0.3 + 0.6 + 0.12).asDiagonal();
  EXPECT_LT((body.inertia - expected).cwiseAbs().maxCoeff(), 1e-14) << body.inertia;
  EXPECT_NEAR((model.X_last_tip.translation() - Eigen::Vector3d(0.4, 0, 0)).norm(), 0, 1e-15);
}

TEST(UrdfLoader, BaseEqualsTipGivesZeroDof) {
  const RobotModel model = load_urdf(test::irb140_path(), "link_3", "link_3");
  EXPECT_EQ(model.dof(), 0);
  EXPECT_TRUE(forward_kinematics(model, Eigen::VectorXd(0)).isApprox(Eigen::Isometry3d::Identity()));
}

TEST(UrdfLoader, SubChainStartsAtTheNamedBase) {
  const RobotModel model = load_urdf(test::irb140_path(), "link_2", "link_5");
  ASSERT_EQ(model.dof(), 3);
  EXPECT_EQ(model.joints[0].name, "joint_3");
  EXPECT_EQ(model.joints[2].name, "joint_5");
}

// --- errors: each message names the file and the element --------------------------------

std::string message_of(const std::function<void()>& load) {
  try {
    load();
  } catch (const UrdfError& e) {
    return e.what();
  }
  return "(no UrdfError thrown)";
}

const char* kTwoLinks = R"(<robot name="r">
  <link name="a"/>
  <link name="b"/>
)";

TEST(UrdfErrors, MissingFile) {
  const std::string msg = message_of([] { load_urdf("/nonexistent/robot.urdf", "a", "b"); });
  EXPECT_NE(msg.find("/nonexistent/robot.urdf: cannot open"), std::string::npos) << msg;
}

TEST(UrdfErrors, MalformedXml) {
  const std::string msg =
      message_of([] { load_urdf_string("<robot name=\"r\"><link name=\"a\"/><link ", "a", "a", "bad.urdf"); });
  EXPECT_EQ(msg.rfind("bad.urdf: not a valid URDF document", 0), 0u) << msg;
  EXPECT_NE(msg.find("urdfdom:"), std::string::npos) << msg;
}

TEST(UrdfErrors, InvalidUrdfElementIsReportedWithUrdfdomsReason) {
  // A revolute joint without <limit>: urdfdom rejects it and names the joint.
  const std::string xml = std::string(kTwoLinks) +
                          R"(<joint name="jx" type="revolute"><parent link="a"/><child link="b"/></joint></robot>)";
  const std::string msg = message_of([&] { load_urdf_string(xml, "a", "b", "nolimit.urdf"); });
  EXPECT_EQ(msg.rfind("nolimit.urdf: ", 0), 0u) << msg;
  EXPECT_NE(msg.find("[jx]"), std::string::npos) << msg;
}

TEST(UrdfErrors, UrdfdomConsoleOutputIsCapturedNotPrinted) {
  ::testing::internal::CaptureStderr();
  ::testing::internal::CaptureStdout();
  const std::string msg =
      message_of([] { load_urdf_string("<robot name=\"r\"><link name=\"a\"/><link ", "a", "a", "q.urdf"); });
  const std::string out = ::testing::internal::GetCapturedStdout();
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(out, "");
  EXPECT_EQ(err, "");
  EXPECT_NE(msg.find("q.urdf"), std::string::npos) << msg;
}

TEST(UrdfErrors, MissingBaseAndTipLinks) {
  std::string msg = message_of([] { load_urdf(test::irb140_path(), "base", "tool0"); });
  EXPECT_EQ(msg.rfind(test::irb140_path() + ": base link 'base' not found", 0), 0u) << msg;
  msg = message_of([] { load_urdf(test::irb140_path(), "base_link", "flange"); });
  EXPECT_EQ(msg.rfind(test::irb140_path() + ": tip link 'flange' not found", 0), 0u) << msg;
}

TEST(UrdfErrors, TipNotADescendantOfBase) {
  const std::string msg = message_of([] { load_urdf(test::irb140_path(), "link_4", "link_2"); });
  EXPECT_EQ(msg.rfind(test::irb140_path() + ": link 'link_2' is not a descendant of link 'link_4'", 0), 0u) << msg;
  EXPECT_NE(msg.find("not a serial chain"), std::string::npos) << msg;
  // Sibling branches: finger and tip both hang off l7.
  const std::string msg2 = message_of([] { load_urdf(test::seven_dof_path(), "finger", "tip"); });
  EXPECT_NE(msg2.find("link 'tip' is not a descendant of link 'finger'"), std::string::npos) << msg2;
}

TEST(UrdfErrors, ZeroJointAxisNamesTheJointAndLine) {
  const std::string xml = std::string(kTwoLinks) + R"(<joint name="bad_axis" type="revolute">
    <parent link="a"/><child link="b"/><axis xyz="0 0 0"/>
    <limit lower="-1" upper="1" velocity="1" effort="1"/></joint></robot>)";
  const std::string msg = message_of([&] { load_urdf_string(xml, "a", "b", "axis.urdf"); });
  // The joint element is on line 4 of the text.
  EXPECT_EQ(msg.rfind("axis.urdf:4: joint 'bad_axis': <axis", 0), 0u) << msg;
  EXPECT_NE(msg.find("<axis xyz=\"0 0 0\"> has zero length"), std::string::npos) << msg;
  // An <axis/> without xyz, and a tiny axis, are caught the same way.
  for (const std::string axis : {"<axis/>", "<axis xyz=\"0 1e-300 0\"/>"}) {
    const std::string xml2 = std::string(kTwoLinks) + "<joint name=\"tiny\" type=\"continuous\">" +
                             "<parent link=\"a\"/><child link=\"b\"/>" + axis + "</joint></robot>";
    const std::string msg2 = message_of([&] { load_urdf_string(xml2, "a", "b", "axis2.urdf"); });
    EXPECT_EQ(msg2.rfind("axis2.urdf:4: joint 'tiny': <axis", 0), 0u) << msg2;
    EXPECT_NE(msg2.find("has zero length"), std::string::npos) << msg2;
  }
}

TEST(UrdfErrors, PlanarAndFloatingJointsOnTheChainAreUnsupported) {
  for (const std::string type : {"planar", "floating"}) {
    const std::string xml = std::string(kTwoLinks) + "<joint name=\"odd\" type=\"" + type +
                            R"("><parent link="a"/><child link="b"/><axis xyz="0 0 1"/></joint></robot>)";
    const std::string msg = message_of([&] { load_urdf_string(xml, "a", "b", "odd.urdf"); });
    EXPECT_EQ(msg.rfind("odd.urdf:4: joint 'odd': type '" + type + "' is not supported", 0), 0u) << msg;
  }
}

TEST(UrdfErrors, InvertedLimits) {
  const std::string xml = std::string(kTwoLinks) + R"(<joint name="inv" type="prismatic">
    <parent link="a"/><child link="b"/><axis xyz="1 0 0"/>
    <limit lower="1" upper="-1" velocity="1" effort="1"/></joint></robot>)";
  const std::string msg = message_of([&] { load_urdf_string(xml, "a", "b", "inv.urdf"); });
  EXPECT_EQ(msg.rfind("inv.urdf:4: joint 'inv': <limit", 0), 0u) << msg;
}

}  // namespace
}  // namespace quatasc::robot
