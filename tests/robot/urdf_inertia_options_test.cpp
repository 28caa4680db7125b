// URDFs as users have them: an inertia that breaks the triangle inequality (the Panda
// link 6 of tests/robot/data/panda_link6_inertia.urdf) loads with one warning naming the
// link, a strict load refuses it, and what is truly broken (negative or NaN mass, NaN
// inertia, a negative principal moment) is refused by both.

#include "robot_test_util.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>

#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

namespace quatasc::robot {
namespace {

std::string panda_path() { return std::string(QUATASC_ROBOT_TEST_DATA_DIR) + "/panda_link6_inertia.urdf"; }

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const UrdfError& e) {
    return e.what();
  }
  return "no error";
}

TEST(UrdfInertia, TriangleInequalityBrokenLoadsWithAWarningNamingTheLink) {
  std::vector<std::string> warnings{"earlier"};
  UrdfOptions options;
  options.warnings = &warnings;
  const RobotModel model = load_urdf(panda_path(), "panda_link0", "panda_link8", options);
  ASSERT_EQ(model.dof(), 2);
  ASSERT_EQ(warnings.size(), 2u);  // appended to what was there
  EXPECT_EQ(warnings[0], "earlier");
  EXPECT_EQ(warnings[1], panda_path() +
                             ":15: link 'panda_link6': <inertial>: <inertia>: principal moments (0.00134, 0.0043, "
                             "0.00596) kg m^2 break the triangle inequality (0.00134 + 0.0043 < 0.00596), so they are "
                             "not the inertia of a rigid body; loaded as written");
  // Loaded as written: the link's mass and inertia are in its body, M(q) stays SPD.
  EXPECT_DOUBLE_EQ(model.joints[1].body.mass, 1.67);
  EXPECT_NEAR(model.joints[1].body.inertia(2, 2), 0.00596, 1e-15);
  const Eigen::MatrixXd M = inertia_matrix(model, Eigen::Vector2d(0.3, 1.1));
  EXPECT_LT((M - M.transpose()).norm(), 1e-15);
  EXPECT_EQ(Eigen::LLT<Eigen::MatrixXd>(M).info(), Eigen::Success);
  // Without a warnings vector the load is the same, silently.
  const RobotModel quiet = load_urdf(panda_path(), "panda_link0", "panda_link8");
  EXPECT_EQ(quiet.joints[1].body.inertia, model.joints[1].body.inertia);
}

TEST(UrdfInertia, StrictLoadRefusesIt) {
  UrdfOptions strict;
  strict.strict = true;
  std::vector<std::string> warnings;
  strict.warnings = &warnings;
  const std::string msg = message_of([&] { load_urdf(panda_path(), "panda_link0", "panda_link8", strict); });
  EXPECT_EQ(msg, panda_path() +
                     ":15: link 'panda_link6': <inertial>: <inertia>: principal moments (0.00134, 0.0043, 0.00596) kg "
                     "m^2 break the triangle inequality (0.00134 + 0.0043 < 0.00596), so they are not the inertia of a "
                     "rigid body (refused by the strict load)");
  EXPECT_TRUE(warnings.empty());
  // A physical robot loads strictly, with no warning.
  const RobotModel irb140 = load_urdf(test::irb140_path(), "base_link", "tool0", strict);
  EXPECT_EQ(irb140.dof(), 6);
  EXPECT_TRUE(warnings.empty());
}

std::string panda_text() {
  std::ifstream in(panda_path());
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return at == std::string::npos ? text : text.replace(at, from.size(), to);
}

TEST(UrdfInertia, TrulyBrokenInertialsAreRefusedEvenWhenLenient) {
  std::vector<std::string> warnings;
  UrdfOptions lenient;
  lenient.warnings = &warnings;
  const std::string text = panda_text();
  struct Case {
    const char* what;
    std::string xml;
    std::string message_start;
  };
  const std::vector<Case> cases = {
      {"negative mass", replaced(text, "<mass value=\"2.0\"/>", "<mass value=\"-2.0\"/>"),
       "p.urdf:8: link 'panda_link5': <inertial>: <mass value=-2>: must be finite, non-negative"},
      // urdfdom itself refuses a NaN; the loader reports its reason.
      {"NaN mass", replaced(text, "<mass value=\"2.0\"/>", "<mass value=\"nan\"/>"),
       "p.urdf: not a valid URDF document (urdfdom: Inertial: mass [nan] is not a float"},
      {"NaN inertia", replaced(text, "izz=\"0.01\"", "izz=\"nan\""),
       "p.urdf: not a valid URDF document (urdfdom: Inertial: inertia element izz is not a valid double"},
      {"huge mass", replaced(text, "<mass value=\"2.0\"/>", "<mass value=\"1e12\"/>"),
       "p.urdf:8: link 'panda_link5': <inertial>: <mass value=1e+12>: must be finite, non-negative"},
      {"negative principal moment", replaced(text, "izz=\"0.01\"", "izz=\"-0.01\""),
       "p.urdf:8: link 'panda_link5': <inertial>: <inertia>: principal moments (-0.01, 0.02, 0.02) kg m^2 must be "
       "non-negative"},
  };
  for (const Case& c : cases) {
    const std::string msg =
        message_of([&] { load_urdf_string(c.xml, "panda_link0", "panda_link8", "p.urdf", lenient); });
    EXPECT_EQ(msg.rfind(c.message_start, 0), 0u) << c.what << ": " << msg;
    // The file is refused, so link 6's warning is not reported either.
    EXPECT_TRUE(warnings.empty()) << c.what;
  }
}

}  // namespace
}  // namespace quatasc::robot
