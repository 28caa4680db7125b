// The state machine's update() does not allocate: 900 updates through every state of the
// e-stop task, with successes, force-limit stops and resets, under a counting allocator.

#include <quatasc/assembly/state_machine.hpp>
#include <quatasc/assembly/task_file.hpp>

#include "support/counting_allocator.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace qa = quatasc::assembly;

namespace {

constexpr double kDeg = M_PI / 180.0;

qa::TaskSpec estop() {
  qa::LoadOptions options;
  options.check_files_exist = false;
  return qa::load_task_file(std::string(QUATASC_TEST_DATA_DIR) + "/tasks/estop_insertion.yaml", options);
}

}  // namespace

TEST(StateMachine, UpdateDoesNotAllocate) {
  const qa::TaskSpec spec = estop();
  qa::StateMachine sm(spec);
  // The walk of EstopWalksThroughTheSixStates, prepared before counting: 9 samples, 8
  // transitions (the first enters go_to_start, the last enters done; the spiral moves its
  // references in the samples it stays).
  struct Sample {
    double t, x, y, z, fx, fy, fz, tilt_deg;
  };
  const Sample walk[] = {{0.0, 0.05, -0.02, 0.1, 0, 0, 0, 0},
                         {2.0, 0.0004, 0.0016, 0.0152, 0, 0, 0, 36},
                         {3.0, 0.0004, 0.0016, 0.0152, 0.5, -1, 2.6, 36},
                         {3.004, 0.0004, 0.0016, 0.0152, 0.5, -1, 3.1, 36},
                         {3.204, 0.0004, 0.0016, 0.0025, 0.5, -1, 3.1, 36},
                         {3.704, 0.0004, 0.0016, -0.003, 0.6, 0.5, 10, 36},
                         {5.5, 0.0004, 0.0016, -0.003, 0.6, 0.5, 10, 0.9},
                         {6.0, 0.0004, 0.0016, -0.0195, 0.6, 0.5, 15, 0.9},
                         {8.5, 0.0004, 0.0016, 0.031, 0, 0, 0, 0.9}};
  std::vector<qa::Measurements> samples;
  for (const Sample& w : walk) {
    qa::Measurements m = sm.make_measurements();
    m.time = w.t;
    m.outputs << w.x, w.y, w.z, 0, 0, 0;
    m.force = Eigen::Vector3d(w.fx, w.fy, w.fz);
    m.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(w.tilt_deg * kDeg, Eigen::Vector3d::UnitX()));
    samples.push_back(m);
  }
  qa::Measurements overload = samples.back();
  overload.force.x() = spec.limits.force + 10.0;  // every fifth walk ends in a force-limit stop instead

  int transitions = 0, successes = 0, stops = 0;
  std::size_t allocations = 0;
  {
    quatasc::test::AllocationCounter counter;
    for (int i = 0; i < 900; ++i) {
      const int k = i % 9;
      const bool overloaded = k == 8 && (i / 9) % 5 == 4;
      if (sm.update(overloaded ? overload : samples[static_cast<std::size_t>(k)]).entered) ++transitions;
      if (sm.finished()) {
        successes += sm.status() == qa::MachineStatus::kSucceeded;
        stops += sm.stop_reason() == qa::StopReason::kForceLimit;
        sm.reset();
      }
    }
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0u);
  EXPECT_EQ(transitions, 100 * 8);  // the loop really went through every state
  EXPECT_EQ(successes, 80);
  EXPECT_EQ(stops, 20);
}
