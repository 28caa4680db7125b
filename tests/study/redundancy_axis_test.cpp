// compare's redundancy axis takes the redundancy criteria beside the weightings (a criterion
// runs with the task file's M), and every run reports how near it came to a joint limit and
// its least manipulability. Two simulated runs of the e-stop (the same draw, seed 1): the
// paper's weighting alone and joint_limits with it. The criterion reaches the controller of
// the run (the wrist moves differently); it does not keep this task farther from the limits
// (data/reference/criteria_seeds_1_4/README.md): the run's nearest approach is joint 3's,
// the elbow, 0.19 s into go_to_start, the same with and without the criterion.

#include <quatasc/study/study.hpp>

#include <quatasc/controller/redundancy_registry.hpp>
#include <quatasc/controller/weighting_registry.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace quatasc::study {
namespace {

TEST(RedundancyAxis, AcceptsCriteriaWhereWeightingsAreSwept) {
  EXPECT_NO_THROW(
      check_names({"paper", "joint_limits", "manipulability", "posture"}, NameKind::kRedundancy, "--weightings"));
  EXPECT_THROW(check_names({"joint_limits"}, NameKind::kWeighting, "--weighting"), std::invalid_argument);
  try {
    check_names({"joint_limit"}, NameKind::kRedundancy, "--weightings");
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    std::string listed;  // every weighting, then every criterion, as the registries hold them
    for (const std::string& n : valid_names(NameKind::kRedundancy)) listed += (listed.empty() ? "" : ", ") + n;
    EXPECT_EQ(std::string(e.what()), "--weightings: unknown value 'joint_limit'; valid values are [" + listed + "]");
  }
}

TEST(RedundancyAxis, TheDefaultSweepIsTheWeightingsAndTheCriteria) {
  const Sweep defaults = Sweep::standard();
  // Every weighting, then every criterion but kinetic_energy (not pinned: a new one is swept too).
  std::vector<std::string> expected = controller::weighting_names();
  for (const std::string& c : controller::criterion_names())
    if (c != "kinetic_energy") expected.push_back(c);
  EXPECT_EQ(defaults.resolutions, expected);
  EXPECT_EQ(default_redundancy_resolutions(), defaults.resolutions);
  // A criterion needs inequalities: pinv's criterion cells are left out, its weightings kept.
  Sweep o = Sweep::standard();
  o.solvers = {"pinv", "active_set"};
  o.resolutions = {"paper", "joint_limits"};
  o.representations = {"quaternion"};
  o.seeds = 2;
  const std::vector<RunSpec> grid = o.grid();
  ASSERT_EQ(grid.size(), 6u);
  for (const RunSpec& r : grid) EXPECT_FALSE(r.solver == "pinv" && r.resolution == "joint_limits") << r.index;
  EXPECT_EQ(grid.back().solver, "active_set");
  EXPECT_EQ(grid.back().resolution, "joint_limits");
  EXPECT_EQ(grid.back().index, 5);
  o.solvers = {"pinv"};
  o.resolutions = {"posture"};
  EXPECT_THROW(o.grid(), std::invalid_argument);
}

TEST(RedundancyAxis, ACriterionRunsWithTheTaskFilesWeighting) {
  const Sweep o = Sweep::standard();
  RunSpec spec;
  spec.solver = "active_set";
  spec.representation = "quaternion";
  spec.seed = 1;
  spec.resolution = "paper";
  const assembly::RunSummary paper = run_one(o, spec);
  spec.resolution = "joint_limits";
  const assembly::RunSummary limits = run_one(o, spec);
  EXPECT_TRUE(paper.success) << paper.reason;
  EXPECT_TRUE(limits.success) << limits.reason;
  EXPECT_EQ(limits.weighting, "diagonal");  // the task file's M, with the criterion
  for (const assembly::RunSummary* s : {&paper, &limits}) {
    EXPECT_TRUE(std::isfinite(s->min_joint_limit_distance_rad));
    EXPECT_GT(s->min_joint_limit_distance_rad, 0.0);
    EXPECT_TRUE(std::isfinite(s->min_manipulability));
    EXPECT_GT(s->min_manipulability, 0.0);
  }
  EXPECT_GT(std::abs(limits.motion_wrist_rad - paper.motion_wrist_rad), 0.05)
      << paper.motion_wrist_rad << " -> " << limits.motion_wrist_rad;
  // Both stay about 0.51 rad from the nearest limit (measured 0.5149 and 0.5146 rad).
  EXPECT_NEAR(limits.min_joint_limit_distance_rad, paper.min_joint_limit_distance_rad, 0.01);
  // The two columns of compare.csv.
  const std::vector<std::string> header = csv_header(6);
  const std::vector<std::string> row = csv_row(make_run(spec, limits, 6), 6);
  ASSERT_EQ(header.size(), row.size());
  EXPECT_EQ(header[header.size() - 2], "min_joint_limit_distance_rad");
  EXPECT_EQ(header.back(), "min_manipulability");
  EXPECT_NEAR(std::stod(row[row.size() - 2]), limits.min_joint_limit_distance_rad, 1e-8);
}

}  // namespace
}  // namespace quatasc::study
