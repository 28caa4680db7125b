// ChainBuilder: compilation of elements into primitives in both representations, and the
// configuration errors (std::invalid_argument with messages naming element and field).

#include <quatasc/chain/feature_chain.hpp>

#include "chain/chain_test_util.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace quatasc::chain {
namespace {

// Runs f, expects std::invalid_argument whose message contains every fragment.
template <typename F>
void expect_invalid(F&& f, std::initializer_list<const char*> fragments) {
  try {
    f();
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    for (const char* fragment : fragments) {
      EXPECT_NE(what.find(fragment), std::string::npos) << "message '" << what << "' lacks '" << fragment << "'";
    }
  }
}

TEST(ChainBuilder, EstopChainCompilesToOneQuaternionOrThreeRotations) {
  const ChainBuilder b = test::estop_chain_builder(test::estop_case_pose(), Eigen::Vector3d(-1.5, 0.6, 1.5));
  const FeatureChain q = b.build(Representation::kQuaternion);
  EXPECT_EQ(q.num_primitives(), 6);
  EXPECT_EQ(q.num_velocities(), 6);
  EXPECT_EQ(q.num_scalars(), 3);
  EXPECT_EQ(q.feature_quaternion(), 4);
  EXPECT_EQ(q.frame_f1(), 1);
  EXPECT_EQ(q.frame_f2(), 5);
  EXPECT_EQ(q.velocity_names(), (std::vector<std::string>{"x", "y", "z", "Q.wx", "Q.wy", "Q.wz"}));
  EXPECT_EQ(q.scalar_index("z"), 2);
  EXPECT_EQ(q.find_scalar("theta"), -1);

  const FeatureChain e = b.build(Representation::kEuler);
  EXPECT_EQ(e.num_primitives(), 8);
  EXPECT_EQ(e.num_velocities(), 6);
  EXPECT_EQ(e.num_scalars(), 6);
  EXPECT_FALSE(e.has_feature_quaternion());
  EXPECT_EQ(e.frame_f2(), 7);
  EXPECT_EQ(e.scalar_names(), (std::vector<std::string>{"x", "y", "z", "phi", "theta", "psi"}));
  const Element& euler = e.elements()[4];
  EXPECT_EQ(euler.num_primitives, 3);
  EXPECT_EQ(e.primitives()[5].axis, Eigen::Vector3d::UnitY());  // ZYZ: middle axis y
  EXPECT_DOUBLE_EQ(e.initial_coordinates().scalars[4], 0.6);
}

TEST(ChainBuilder, ConstantElementsHaveNoColumns) {
  ChainBuilder b;
  b.frame_f1()
      .rotation("r", Eigen::Vector3d(0, 0, 3), Role::kConstant, 0.5)
      .euler("tilt", geometry::EulerSequence::XYZ, Eigen::Vector3d(0.1, 0.2, 0.3), Role::kConstant)
      .quaternion("Q", Role::kFeature)
      .translation("d", Eigen::Vector3d::UnitX())
      .frame_f2();
  for (Representation rep : {Representation::kQuaternion, Representation::kEuler}) {
    const FeatureChain c = b.build(rep);
    EXPECT_EQ(c.num_velocities(), 4);
    EXPECT_EQ(c.num_primitives(), 4);  // constant Euler stays one constant quaternion
    EXPECT_EQ(c.feature_quaternion(), 2);
    EXPECT_DOUBLE_EQ(c.primitives()[0].axis.norm(), 1.0);  // normalized
  }
  FeatureChain c = b.build();
  c.set_constant_value("r", 0.7);
  EXPECT_DOUBLE_EQ(c.primitives()[0].value, 0.7);
  expect_invalid([&] { c.set_constant_value("d", 1.0); }, {"'d'", "not a constant"});
  expect_invalid([&] { c.set_constant_rotation("tilt", Eigen::Quaterniond(2, 0, 0, 0)); }, {"tilt", "not unit"});
}

TEST(ChainBuilder, BadDataThrowsWithClearMessages) {
  ChainBuilder b;
  b.translation("x", Eigen::Vector3d::UnitX());
  expect_invalid([&] { b.translation("y", Eigen::Vector3d::Zero()); },
                 {"element #1", "'y'", "translation axis", "zero length"});
  expect_invalid([&] { b.rotation("r", Eigen::Vector3d(0, 0, 1e-12)); }, {"'r'", "rotation axis", "zero length"});
  expect_invalid([&] { b.quaternion("q", Role::kFeature, Eigen::Quaterniond(1, 1, 0, 0)); }, {"'q'", "not unit"});
  expect_invalid([&] { b.fixed("f", Eigen::Vector3d::Zero(), Eigen::Quaterniond(0.5, 0, 0, 0)); }, {"'f'", "not unit"});
  Eigen::Isometry3d sheared = Eigen::Isometry3d::Identity();
  sheared.linear()(0, 1) = 0.3;
  expect_invalid([&] { b.fixed("g", sheared); }, {"'g'", "not a rotation"});
  expect_invalid([&] { b.translation("x", Eigen::Vector3d::UnitY()); }, {"'x'", "already used"});
  expect_invalid([&] { b.translation("", Eigen::Vector3d::UnitY()); }, {"name is empty"});
  b.quaternion("Q", Role::kFeature);
  expect_invalid([&] { b.quaternion("Q2", Role::kFeature); }, {"'Q2'", "second feature quaternion", "§3.1"});
  expect_invalid([&] { b.euler("E", geometry::EulerSequence::ZYZ, Eigen::Vector3d::Zero()); },
                 {"'E'", "second feature quaternion"});
  b.quaternion("Q3", Role::kConstant, Eigen::Quaterniond(0, 0, 1, 0));  // constant ones are fine
  expect_invalid(
      [&] {
        b.euler("E", geometry::EulerSequence::ZYZ, Eigen::Vector3d::Zero(), Role::kConstant, {"a", "x", "c"});
      },
      {"'x'", "already used"});
  expect_invalid([&] { b.build(); }, {"f1 is not marked"});
  expect_invalid([&] { ChainBuilder().frame_f2(); }, {"f2 marked before f1"});
  expect_invalid([&] { ChainBuilder().frame_f1().frame_f1(); }, {"f1 is marked twice"});
  expect_invalid([&] { ChainBuilder().frame_f1().build(); }, {"f2 is not marked"});
  const FeatureChain chain = test::estop_chain_builder(test::estop_case_pose(), Eigen::Vector3d::Zero()).build();
  expect_invalid([&] { chain.scalar_index("theta"); }, {"unknown feature coordinate 'theta'", "[x, y, z]"});
  expect_invalid([&] { chain.element_index("button"); }, {"unknown element 'button'", "case_to_hole", "Q"});
}

}  // namespace
}  // namespace quatasc::chain
