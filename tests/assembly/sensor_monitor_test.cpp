// The sensor fault detector and the fault injector on their own (no simulation): each
// check and each injected kind on synthetic readings, the --inject-fault syntax, the
// solver decorator, and no allocation in the per-sample calls.

#include <quatasc/assembly/fault_injection.hpp>
#include <quatasc/assembly/runner.hpp>
#include <quatasc/assembly/sensor_monitor.hpp>
#include <quatasc/assembly/task_file.hpp>

#include <support/counting_allocator.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <string>

namespace quatasc::assembly {
namespace {

constexpr double kH = 0.004;

const TaskSpec& estop_spec() {
  static const TaskSpec spec = load_task_file(default_task_file());
  return spec;
}

task::WrenchReading reading(double time, double fz = 0.0) {
  task::WrenchReading r;
  r.time = time;
  r.wrench << 0.1, -0.2, fz, 0.01, 0.02, -0.01;
  return r;
}

// ---- SensorMonitor --------------------------------------------------------------------------

struct MonitorFixture : ::testing::Test {
  StateMachine machine{estop_spec()};
  int search = machine.find_state("search");
  int centre = machine.find_state("centre");
};

TEST_F(MonitorFixture, CleanReadingsAreAccepted) {
  SensorMonitor m({}, 50.0, machine);
  for (int k = 0; k < 100; ++k)
    EXPECT_EQ(m.check(reading(k * kH, 5.0 * std::sin(0.1 * k)), k, k * kH, search), SensorFault::kNone);
  EXPECT_EQ(m.first_fault().fault, SensorFault::kNone);
  EXPECT_EQ(m.describe(m.first_fault(), machine), "");
}

TEST_F(MonitorFixture, NonFiniteAndInvalidReadingsAreFaultsAtOnce) {
  for (const double bad : {std::nan(""), std::numeric_limits<double>::infinity()}) {
    for (int component = 0; component < 6; ++component) {
      SensorMonitor m({}, 50.0, machine);
      EXPECT_EQ(m.check(reading(0.0), 0, 0.0, search), SensorFault::kNone);
      task::WrenchReading r = reading(kH);
      r.wrench[component] = bad;
      EXPECT_EQ(m.check(r, 1, kH, search), SensorFault::kNonFinite) << component;
      EXPECT_EQ(m.first_fault().sample, 1);
      EXPECT_EQ(m.first_fault().stop_reason, StopReason::kInvalidMeasurement);
    }
  }
  SensorMonitor m({}, 50.0, machine);
  task::WrenchReading r = reading(std::nan(""));
  EXPECT_EQ(m.check(r, 0, 0.0, search), SensorFault::kNonFinite);
  SensorMonitor m2({}, 50.0, machine);
  r = reading(0.0);
  r.valid = false;
  EXPECT_EQ(m2.check(r, 0, 0.0, search), SensorFault::kInvalid);
}

TEST_F(MonitorFixture, StaleAfterExactlyTheConfiguredNumberOfSamples) {
  for (const int periods : {1, 3, 5}) {
    SensorMonitorSettings s;
    s.stale_periods = periods;
    SensorMonitor m(s, 50.0, machine);
    int k = 0;
    for (; k < 10; ++k) ASSERT_EQ(m.check(reading(k * kH), k, k * kH, search), SensorFault::kNone);
    const double frozen = (k - 1) * kH;
    int detected = -1;
    for (int j = 0; j < 10 && detected < 0; ++j, ++k)
      if (m.check(reading(frozen), k, k * kH, search) == SensorFault::kStale) detected = j + 1;
    EXPECT_EQ(detected, periods);
    EXPECT_EQ(m.first_fault().value, periods);
  }
  // A stamp going backwards is not new; fewer repeats than the bound are tolerated.
  SensorMonitor m({}, 50.0, machine);
  EXPECT_EQ(m.check(reading(1.0), 0, 0.0, search), SensorFault::kNone);
  EXPECT_EQ(m.check(reading(0.9), 1, kH, search), SensorFault::kNone);
  EXPECT_EQ(m.check(reading(0.9), 2, 2 * kH, search), SensorFault::kNone);
  EXPECT_EQ(m.check(reading(1.1), 3, 3 * kH, search), SensorFault::kNone);
  EXPECT_EQ(m.check(reading(1.1), 4, 4 * kH, search), SensorFault::kNone);
  EXPECT_EQ(m.check(reading(1.1), 5, 5 * kH, search), SensorFault::kNone);
  EXPECT_EQ(m.check(reading(1.1), 6, 6 * kH, search), SensorFault::kStale);
}

TEST_F(MonitorFixture, SpikesAgainstTheBoundsAndTheForceLimit) {
  SensorMonitor m({}, 50.0, machine);
  EXPECT_EQ(m.check(reading(0.0, 0.0), 0, 0.0, search), SensorFault::kNone);
  EXPECT_EQ(m.check(reading(kH, 99.0), 1, kH, search), SensorFault::kNone);           // under the 100 N bound
  EXPECT_EQ(m.check(reading(2 * kH, -2.0), 2, 2 * kH, search), SensorFault::kSpike);  // 101 N change
  EXPECT_NEAR(m.first_fault().value, 101.0, 1e-9);
  EXPECT_EQ(m.first_fault().stop_reason, StopReason::kInvalidMeasurement);  // |F| = 2 N
  const std::string text = m.describe(m.first_fault(), machine);
  EXPECT_EQ(text,
            "sensor fault: spike (|dF| = 101.0 N in one sample, bound 100.0; |F| = 2.0 N) in state 'search' at "
            "t = 0.008 s (sample 2)");

  SensorMonitor big({}, 50.0, machine);
  EXPECT_EQ(big.check(reading(0.0), 0, 0.0, centre), SensorFault::kNone);
  EXPECT_EQ(big.check(reading(kH, -500.0), 1, kH, centre), SensorFault::kSpike);
  EXPECT_EQ(big.first_fault().stop_reason, StopReason::kForceLimit);

  SensorMonitor torque({}, 50.0, machine);
  task::WrenchReading r = reading(0.0);
  EXPECT_EQ(torque.check(r, 0, 0.0, centre), SensorFault::kNone);
  r.time = kH;
  r.wrench[4] += 10.5;
  EXPECT_EQ(torque.check(r, 1, kH, centre), SensorFault::kSpike);
  EXPECT_TRUE(torque.first_fault().torque);
}

TEST_F(MonitorFixture, TheFirstReadingAfterATareIsNotComparedWithTheOneBefore) {
  SensorMonitor m({}, 50.0, machine);
  EXPECT_EQ(m.check(reading(0.0, 120.0), 0, 0.0, search), SensorFault::kNone);
  m.tared();
  EXPECT_EQ(m.check(reading(kH, 0.0), 1, kH, search), SensorFault::kNone);
  EXPECT_EQ(m.check(reading(2 * kH, 120.0), 2, 2 * kH, search), SensorFault::kSpike);
}

TEST_F(MonitorFixture, FreeSpaceLowPassSeesASlowDriftButNotAFastContact) {
  SensorMonitorSettings s;
  s.free_space_states = {"search"};
  // A contact: 0.4 N per sample up to the 3 N guard (8 samples), then the state changes.
  {
    SensorMonitor m(s, 50.0, machine);
    int k = 0;
    for (; k < 100; ++k) ASSERT_EQ(m.check(reading(k * kH), k, k * kH, search), SensorFault::kNone);
    for (int j = 1; j <= 8; ++j, ++k)
      ASSERT_EQ(m.check(reading(k * kH, 0.4 * j), k, k * kH, search), SensorFault::kNone);
    // The same readings in a state not declared free space are never checked.
    for (int j = 0; j < 500; ++j, ++k) ASSERT_EQ(m.check(reading(k * kH, 20.0), k, k * kH, centre), SensorFault::kNone);
  }
  // A drift of 2 N/s: detected when the bias is 1.5 N + r·τ(1 − e^{−t/τ}), ≈ 1.7 N.
  {
    SensorMonitor m(s, 50.0, machine);
    int k = 0;
    double bias = 0;
    for (; k < 2000; ++k) {
      bias = 2.0 * k * kH;
      if (m.check(reading(k * kH, bias), k, k * kH, search) != SensorFault::kNone) break;
    }
    EXPECT_EQ(m.first_fault().fault, SensorFault::kFreeSpaceForce);
    EXPECT_GT(bias, 1.6);
    EXPECT_LT(bias, 1.75);
    EXPECT_GT(m.first_fault().value, 1.5);
  }
}

TEST_F(MonitorFixture, ConfigurationErrorsNameTheFieldAndTheValidStates) {
  SensorMonitorSettings s;
  s.free_space_states = {"serch"};
  try {
    SensorMonitor m(s, 50.0, machine);
    FAIL() << "an unknown state was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(
        std::string(e.what()).find("free-space state 'serch' is not a state of the task; states are [go_to_start, "
                                   "search, spiral, centre, reorient, align, release, done]"),
        std::string::npos)
        << e.what();
  }
  SensorMonitorSettings zero;
  zero.stale_periods = 0;
  EXPECT_THROW(SensorMonitor(zero, 50.0, machine), std::invalid_argument);
  SensorMonitorSettings negative;
  negative.spike_force = -1.0;
  EXPECT_THROW(SensorMonitor(negative, 50.0, machine), std::invalid_argument);
}

// ---- FaultInjector -------------------------------------------------------------------------

TEST(FaultInjection, ParsesTheCommandLineSyntax) {
  FaultSpec f = parse_fault_spec("stale@3.5,samples=10");
  EXPECT_EQ(f.kind, FaultKind::kStale);
  EXPECT_EQ(f.start, 3.5);
  EXPECT_EQ(f.samples, 10);
  f = parse_fault_spec("spike@2");
  EXPECT_EQ(f.magnitude, 500.0);
  EXPECT_EQ(f.axis, 2);
  f = parse_fault_spec("drift@1,magnitude=-0.5,axis=1");
  EXPECT_EQ(f.samples, 0);
  EXPECT_EQ(f.magnitude, -0.5);
  EXPECT_EQ(f.axis, 1);
  f = parse_fault_spec("iteration_limit@0,every=50");
  EXPECT_EQ(f.kind, FaultKind::kSolverIterationLimit);
  EXPECT_EQ(f.every, 50);
  EXPECT_EQ(f.samples, 1);
  const auto error = [](const std::string& text) {
    try {
      parse_fault_spec(text);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(error("nann@1"),
            "--inject-fault 'nann@1': unknown kind 'nann'; kinds are [nan, inf, stale, spike, drift, infeasible, "
            "iteration_limit, numerical_error, segfault]");
  EXPECT_NE(error("nan").find("expected KIND@T"), std::string::npos);
  EXPECT_EQ(error("nan@x"), "--inject-fault 'nan@x': time 'x' is not a finite number");
  EXPECT_EQ(error("nan@-1"), "--inject-fault 'nan@-1': time must be ≥ 0");
  EXPECT_EQ(error("stale@1,samples=2.5"),
            "--inject-fault 'stale@1,samples=2.5': samples '2.5' is not a non-negative integer");
  EXPECT_NE(error("spike@1,axis=6").find("axis must be 0-5"), std::string::npos);
  EXPECT_NE(error("spike@1,size=3").find("unknown key 'size'; keys are [samples, every, magnitude, axis]"),
            std::string::npos);
  EXPECT_NE(error("spike@1,magnitude=nan").find("not a finite number"), std::string::npos);
  EXPECT_THROW(FaultInjector({parse_fault_spec("infeasible@0,every=5,samples=6")}, kH), std::invalid_argument);
}

TEST(FaultInjection, EachSensorKindOnTheSamplesItCovers) {
  FaultInjector inj({parse_fault_spec("nan@0.004"), parse_fault_spec("inf@0.008"),
                     parse_fault_spec("spike@0.012,magnitude=7,axis=4"), parse_fault_spec("stale@0.016,samples=2")},
                    kH);
  EXPECT_FALSE(inj.has_solver_faults());
  const task::WrenchReading r0 = reading(0.0, 1.0);
  EXPECT_EQ(inj.sensor(0, 0.0, r0).wrench, r0.wrench);
  EXPECT_TRUE(inj.sensor(1, kH, reading(kH)).wrench.array().isNaN().all());
  const task::WrenchReading& inf = inj.sensor(2, 2 * kH, reading(2 * kH));
  EXPECT_TRUE(std::isinf(inf.wrench[2]));
  EXPECT_TRUE(std::isfinite(inf.wrench[0]));
  EXPECT_NEAR(inj.sensor(3, 3 * kH, reading(3 * kH)).wrench[4], 0.02 + 7.0, 1e-12);
  // Stale: samples 4 and 5 repeat sample 3's reading (stamp included), sample 6 is fresh.
  EXPECT_EQ(inj.sensor(4, 4 * kH, reading(4 * kH, 9.0)).time, 3 * kH);
  const task::WrenchReading& stale = inj.sensor(5, 5 * kH, reading(5 * kH, 9.0));
  EXPECT_EQ(stale.time, 3 * kH);
  EXPECT_NEAR(stale.wrench[4], 7.02, 1e-12);
  EXPECT_EQ(inj.sensor(6, 6 * kH, reading(6 * kH, 9.0)).time, 6 * kH);
  EXPECT_EQ(inj.corrupted_sensor_samples(), 5);
  EXPECT_EQ(inj.forced_solver_samples(), 0);
}

TEST(FaultInjection, DriftGrowsFromItsStartAndATareZeroesIt) {
  FaultInjector inj({parse_fault_spec("drift@1,magnitude=2")}, kH);
  EXPECT_EQ(inj.sensor(0, 0.5, reading(0.5)).wrench[2], 0.0);
  EXPECT_NEAR(inj.sensor(1, 1.5, reading(1.5)).wrench[2], 1.0, 1e-12);
  inj.tared(1.5);
  EXPECT_NEAR(inj.sensor(2, 1.5, reading(1.5)).wrench[2], 0.0, 1e-12);
  EXPECT_NEAR(inj.sensor(3, 2.0, reading(2.0)).wrench[2], 1.0, 1e-12);
}

// A backend that answers kSolved with x = 1 and counts its solves.
class StubSolver final : public qp::Solver {
 public:
  explicit StubSolver(int* calls) : calls_(calls) {}
  const char* name() const override { return "stub"; }
  qp::Capabilities capabilities() const override {
    qp::Capabilities c;
    c.inequalities = c.warm_start = c.real_time_safe = true;
    return c;
  }
  void setup(const qp::Dimensions&) override {}
  qp::Status solve(const qp::Problem&, const qp::Solution*, qp::Solution& s) noexcept override {
    ++*calls_;
    s.x.setOnes();
    return qp::Status::kSolved;
  }

 private:
  int* calls_;
};

TEST(FaultInjection, SolverDecoratorFailsTheChosenSamplesAndForwardsTheOthers) {
  int calls = 0;
  const controller::SolverFactory stub = [&calls] { return std::make_unique<StubSolver>(&calls); };
  FaultInjector inj({parse_fault_spec("numerical_error@0.008,samples=2,every=5")}, kH);
  const controller::SolverFactory factory = inj.wrap(stub);
  std::unique_ptr<qp::Solver> a = factory(), b = factory();
  EXPECT_STREQ(a->name(), "stub");
  EXPECT_TRUE(a->capabilities().inequalities);
  qp::Problem p;
  qp::Solution s;
  s.x = Eigen::VectorXd::Constant(3, 5.0);
  std::string pattern;
  for (int k = 0; k < 12; ++k) {
    inj.sensor(k, k * kH, reading(k * kH));
    const qp::Status sa = a->solve(p, &s, s);
    const qp::Status sb = b->solve(p, &s, s);  // every solver of the sample sees the same fault
    EXPECT_EQ(sa, sb);
    pattern += sa == qp::Status::kSolved ? '.' : 'x';
    if (sa != qp::Status::kSolved) {
      EXPECT_TRUE(s.x.isZero(0.0));
    }
  }
  EXPECT_EQ(pattern, "..xx...xx...");
  EXPECT_EQ(calls, 2 * 8);  // forced samples never reach the backend
  EXPECT_EQ(inj.forced_solver_samples(), 4);
  // A forced sample in which nothing is solved (the one that ends a run) does not count.
  inj.sensor(12, 12 * kH, reading(12 * kH));
  EXPECT_NE(inj.forced_status(), qp::Status::kSolved);
  EXPECT_EQ(inj.forced_solver_samples(), 4);

  // Without solver faults the factory is returned as it was (no decorator).
  FaultInjector none({parse_fault_spec("nan@1")}, kH);
  EXPECT_STREQ(none.wrap(stub)()->name(), "stub");
}

TEST(FaultInjection, PerSampleCallsDoNotAllocate) {
  StateMachine machine(estop_spec());
  SensorMonitorSettings settings;
  settings.free_space_states = {"search"};
  SensorMonitor monitor(settings, 50.0, machine);
  FaultInjector inj({parse_fault_spec("drift@0.1,magnitude=1"), parse_fault_spec("stale@0.2,samples=2"),
                     parse_fault_spec("spike@0.3,magnitude=50"), parse_fault_spec("iteration_limit@0,every=7")},
                    kH);
  const int search = machine.find_state("search");
  int faults = 0;
  test::AllocationCounter counter;
  for (int k = 0; k < 1000; ++k) {
    const task::WrenchReading& r = inj.sensor(k, k * kH, reading(k * kH));
    if (monitor.check(r, k, k * kH, search) != SensorFault::kNone) ++faults;
    if (k == 500) {
      monitor.tared();
      inj.tared(k * kH);
    }
  }
  EXPECT_EQ(counter.count(), 0u) << test::AllocationCounter::mechanism();
  EXPECT_GT(faults, 0);  // the loop did exercise the fault paths
}

}  // namespace
}  // namespace quatasc::assembly
