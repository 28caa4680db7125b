// The registry: names, capabilities, and the error that lists the valid names.

#include <quatasc/solvers/registry/registry.hpp>

#include <gtest/gtest.h>

#include <stdexcept>

namespace quatasc {
namespace {

TEST(Registry, MakesEveryBackendByName) {
  const std::vector<std::string> names = solvers::available();
#if QUATASC_TEST_WITH_IPOPT
  ASSERT_EQ(names, (std::vector<std::string>{"pinv", "active_set", "ipopt"}));
#else
  ASSERT_EQ(names, (std::vector<std::string>{"pinv", "active_set"}));  // QUATASC_WITH_IPOPT=OFF
#endif
  const qp::Capabilities expected[] = {{false, false, true}, {true, true, true}, {true, false, false}};
  for (std::size_t i = 0; i < names.size(); ++i) {
    auto solver = solvers::make(names[i]);
    ASSERT_NE(solver, nullptr);
    EXPECT_EQ(solver->name(), names[i]);
    EXPECT_EQ(solver->capabilities().inequalities, expected[i].inequalities) << names[i];
    EXPECT_EQ(solver->capabilities().warm_start, expected[i].warm_start) << names[i];
    EXPECT_EQ(solver->capabilities().real_time_safe, expected[i].real_time_safe) << names[i];
  }
}

TEST(Registry, UnknownNameListsTheValidOnes) {
  try {
    solvers::make("qpoases");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
#if QUATASC_TEST_WITH_IPOPT
    EXPECT_STREQ(e.what(), "unknown solver 'qpoases'; valid solvers are [pinv, active_set, ipopt]");
#else
    EXPECT_STREQ(e.what(), "unknown solver 'qpoases'; valid solvers are [pinv, active_set]");
#endif
  }
  EXPECT_THROW(solvers::make(""), std::invalid_argument);
  EXPECT_THROW(solvers::make("PINV"), std::invalid_argument);
}

}  // namespace
}  // namespace quatasc
