// The registry: names, declared capabilities, and the error that lists the valid names.
// Nothing here pins the list of backends: a new one is checked by the same invariants.

#include <quatasc/solvers/registry/registry.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

namespace quatasc {
namespace {

bool has(const std::vector<std::string>& names, const std::string& name) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

TEST(Registry, MakesEveryBackendByName) {
  const std::vector<std::string> names = solvers::backend_names();
  EXPECT_TRUE(has(names, "pinv") && has(names, "active_set"));
  EXPECT_EQ(has(names, "ipopt"), QUATASC_TEST_WITH_IPOPT != 0);
  for (const std::string& name : names) {
    auto solver = solvers::make(name);
    ASSERT_NE(solver, nullptr);
    EXPECT_EQ(solver->name(), name);
    const qp::Capabilities c = solver->capabilities();
    EXPECT_TRUE(std::isfinite(c.accuracy) && c.accuracy > 0.0 && c.accuracy < 1e-3) << name;
    EXPECT_TRUE(std::isfinite(c.hierarchy.proximal_weight) && c.hierarchy.proximal_weight >= 0.0) << name;
    // A backend that needs H ≻ 0 cannot run a cascade level (semidefinite in x) without ρ.
    if (c.inequalities && c.needs_positive_definite_hessian) {
      EXPECT_GT(c.hierarchy.proximal_weight, 0.0) << name;
    }
  }
}

// What the built-in backends declare, field by field.
TEST(Registry, BuiltInCapabilities) {
  struct Expected {
    bool inequalities, warm_start, real_time_safe, thread_safe, positive_definite;
    double accuracy, proximal_weight;
    bool faces_as_equalities;
  };
  const std::map<std::string, Expected> built_in{
      {"pinv", {false, false, true, true, true, 1e-8, 1e-4, false}},
      {"active_set", {true, true, true, true, true, 1e-8, 1e-4, false}},
      {"ipopt", {true, false, false, false, false, 1e-6, 0.0, true}},
  };
  for (const std::string& name : solvers::backend_names()) {
    const auto it = built_in.find(name);
    if (it == built_in.end()) continue;  // a backend added later: the invariants above
    const Expected& e = it->second;
    const qp::Capabilities c = solvers::make(name)->capabilities();
    EXPECT_EQ(c.inequalities, e.inequalities) << name;
    EXPECT_EQ(c.warm_start, e.warm_start) << name;
    EXPECT_EQ(c.real_time_safe, e.real_time_safe) << name;
    EXPECT_EQ(c.thread_safe, e.thread_safe) << name;
    EXPECT_EQ(c.needs_positive_definite_hessian, e.positive_definite) << name;
    EXPECT_EQ(c.accuracy, e.accuracy) << name;
    EXPECT_EQ(c.hierarchy.proximal_weight, e.proximal_weight) << name;
    EXPECT_EQ(c.hierarchy.faces_as_equalities, e.faces_as_equalities) << name;
  }
}

TEST(Registry, UnknownNameListsTheValidOnes) {
  std::string listed;
  for (const std::string& name : solvers::backend_names()) listed += (listed.empty() ? "" : ", ") + name;
  try {
    solvers::make("qpoases");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "unknown solver 'qpoases'; valid solvers are [" + listed + "]");
  }
  EXPECT_THROW(solvers::make(""), std::invalid_argument);
  EXPECT_THROW(solvers::make("PINV"), std::invalid_argument);
}

}  // namespace
}  // namespace quatasc
