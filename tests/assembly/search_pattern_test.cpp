// Search patterns: the spiral path (arc length, pitch, radius bound, velocity), a state
// that runs one (references move every sample around the entry point, with the path
// velocity as feed-forward, and stop moving when the state is left), the task-file syntax
// and its errors, and no allocation in update().

#include <quatasc/assembly/search_pattern.hpp>
#include <quatasc/assembly/state_machine.hpp>
#include <quatasc/assembly/task_file.hpp>

#include "support/counting_allocator.hpp"
#include "support/text_inputs.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace qa = quatasc::assembly;

namespace {

constexpr double kH = 0.004;

qa::TaskSpec parse(const std::string& text) {
  qa::LoadOptions options;
  options.check_files_exist = false;
  return qa::parse_task(text, "spiral.yaml", "/", options);
}

// Outputs x, y, z (lengths) and wx (angular velocity). State `search` presses along z and
// spirals in (x, y) until z drops below −2 mm; `pattern_text` is spliced into the state.
std::string spiral_task(const std::string& pattern_text) {
  return R"(robot: {urdf: r.urdf}
scene: s.yaml
control: {period: 0.004}
limits: {force: 50, torque: 5}
frames: {o1: {position: [0, 0, 0]}}
chain:
  f1_f2:
    - translation: {name: x, axis: x}
    - translation: {name: y, axis: y}
    - translation: {name: z, axis: z}
    - quaternion: {name: Q}
outputs:
  - {name: x, coordinate: x}
  - {name: y, coordinate: y}
  - {name: z, coordinate: z}
  - {name: wx, angular_velocity: x}
gains:
  x: {position: 2.0}
  y: {position: 2.0}
  z: {position: 2.0, force: 0.001}
  wx: {position: 2.0}
states:
  - name: search
    outputs:
      x: {mode: position, position: hold}
      y: {mode: position, position: 0.004}
      z: {mode: force, force: 5.0}
      wx: {mode: free}
)" + pattern_text +
         R"(    guards:
      - when: {output: {name: z, below: -0.002}}
        next: centre
    timeout: 20.0
  - name: centre
    outputs:
      x: {mode: position, position: hold}
      y: {mode: position, position: hold}
      z: {mode: force, force: 10.0}
      wx: {mode: free}
    guards: [{when: {time_in_state: {at_least: 1.0}}, next: done}]
    timeout: 2.0
  - name: done
    terminal: success
)";
}

const std::string kSpiral =
    "    pattern: {spiral: {outputs: [x, y], pitch: 0.0015, max_radius: 0.006, speed: 0.005}}\n";

std::string error_of(const std::string& text) {
  return quatasc::test::error_of<qa::TaskFileError>([&] { parse(text); });
}

}  // namespace

TEST(SpiralPath, TracesTheArchimedeanSpiralAtConstantSpeed) {
  const double pitch = 0.0015, max_radius = 0.006, speed = 0.005;
  qa::SpiralPath path(pitch, max_radius, speed);
  const double b = pitch / (2.0 * M_PI);
  // Starts at the centre, heading along u at the path speed.
  const qa::PatternPoint p0 = path.at(0.0);
  EXPECT_EQ(p0.offset.norm(), 0.0);
  EXPECT_NEAR(p0.velocity.x(), speed, 1e-12);
  EXPECT_NEAR(p0.velocity.y(), 0.0, 1e-12);
  // Sampled at 1 kHz: the chord lengths add up to speed · t, the radius is b φ with φ the
  // unwrapped polar angle (one pitch per turn), the velocity is the rate of the offset and
  // has the path speed, and the radius never exceeds max_radius.
  const double end = 2.0 * path.length_to_max_radius() / speed;  // half of it on the last circle
  double length = 0.0, unwrapped = 0.0, last_angle = 0.0, max_r = 0.0;
  Eigen::Vector2d previous = p0.offset;
  const double dt = 1e-3;
  for (int k = 1; k * dt <= end; ++k) {
    const double t = k * dt;
    const qa::PatternPoint p = path.at(t);
    length += (p.offset - previous).norm();
    const double angle = std::atan2(p.offset.y(), p.offset.x());
    double step = angle - last_angle;
    step -= 2.0 * M_PI * std::round(step / (2.0 * M_PI));
    unwrapped += step;
    last_angle = angle;
    const double r = p.offset.norm();
    max_r = std::max(max_r, r);
    if (speed * t < path.length_to_max_radius()) {
      EXPECT_NEAR(r, b * unwrapped, 2e-6) << "t = " << t;
    } else {
      EXPECT_NEAR(r, max_radius, 1e-12) << "t = " << t;
    }
    EXPECT_NEAR(p.velocity.norm(), speed, 1e-9) << "t = " << t;
    const qa::PatternPoint ahead = qa::SpiralPath(pitch, max_radius, speed).at(t + 1e-7);
    EXPECT_LT((((ahead.offset - p.offset) / 1e-7) - p.velocity).norm(), 1e-5 * speed) << "t = " << t;
    previous = p.offset;
  }
  EXPECT_NEAR(length, speed * std::floor(end / dt) * dt, 1e-6);
  EXPECT_NEAR(max_r, max_radius, 1e-9);
  // Four turns reach 6 mm at a 1.5 mm pitch.
  EXPECT_NEAR(path.phi_max(), 4.0 * 2.0 * M_PI, 1e-9);
  // The closed-form arc length against a trapezoidal integral of b √(1 + φ²).
  double integral = 0.0;
  const int steps = 200000;
  for (int i = 0; i < steps; ++i) {
    const double a = path.phi_max() * i / steps, c = path.phi_max() * (i + 1) / steps;
    integral += 0.5 * (c - a) * b * (std::sqrt(1 + a * a) + std::sqrt(1 + c * c));
  }
  EXPECT_NEAR(path.arc_length(path.phi_max()), integral, 1e-9);
}

TEST(SpiralPath, RejectsNonPositiveParameters) {
  EXPECT_THROW(qa::SpiralPath(0.0, 0.006, 0.005), std::invalid_argument);
  EXPECT_THROW(qa::SpiralPath(0.0015, -1.0, 0.005), std::invalid_argument);
  EXPECT_THROW(qa::SpiralPath(0.0015, 0.006, std::nan("")), std::invalid_argument);
  qa::SpiralPath none;  // default: no motion
  EXPECT_EQ(none.at(3.0).offset.norm(), 0.0);
}

TEST(SearchPattern, StateMovesItsReferencesAroundTheEntryPoint) {
  const qa::TaskSpec spec = parse(spiral_task(kSpiral));
  ASSERT_TRUE(spec.states[0].pattern);
  EXPECT_EQ(spec.states[0].pattern->line, 29);
  qa::StateMachine sm(spec);
  qa::Measurements m = sm.make_measurements();
  m.outputs << 0.0012, -0.0007, 0.005, 0.0;  // x is held where the state is entered
  m.time = 1.0;
  sm.update(m);
  ASSERT_EQ(sm.state_name(sm.state()), "search");
  EXPECT_TRUE(sm.pattern_active());
  EXPECT_EQ(sm.pattern_outputs()[0], 0);
  EXPECT_EQ(sm.pattern_outputs()[1], 1);
  qa::SpiralPath reference(0.0015, 0.006, 0.005);
  for (int k = 0; k < 1000; ++k) {
    m.time = 1.0 + k * kH;
    sm.update(m);
    const qa::PatternPoint p = reference.at(k * kH);
    const auto& c = sm.commands();
    EXPECT_NEAR(c[0].reference(), 0.0012 + p.offset.x(), 1e-15);
    EXPECT_NEAR(c[1].reference(), 0.004 + p.offset.y(), 1e-15);
    EXPECT_NEAR(c[0].velocity, p.velocity.x(), 1e-15);
    EXPECT_NEAR(c[1].velocity, p.velocity.y(), 1e-15);
    EXPECT_EQ(c[2].mode, quatasc::task::ControlMode::kForce);
    EXPECT_EQ(c[2].reference(), 5.0);
  }
  // The drop below −2 mm ends the search; the next state holds still.
  m.time += kH;
  m.outputs[2] = -0.0025;
  sm.update(m);
  EXPECT_EQ(sm.state_name(sm.state()), "centre");
  EXPECT_FALSE(sm.pattern_active());
  EXPECT_EQ(sm.pattern_outputs()[0], -1);
  EXPECT_EQ(sm.commands()[0].velocity, 0.0);
  EXPECT_EQ(sm.commands()[0].reference(), 0.0012);  // hold: the measured x at the entry
  // A new run starts the spiral again at its centre.
  sm.reset();
  m.outputs[2] = 0.005;
  m.time = 0.0;
  sm.update(m);
  EXPECT_NEAR(sm.commands()[0].reference(), 0.0012, 1e-15);
  EXPECT_NEAR(sm.commands()[0].velocity, 0.005, 1e-15);
}

TEST(SearchPattern, UpdateDoesNotAllocate) {
  const qa::TaskSpec spec = parse(spiral_task(kSpiral));
  qa::StateMachine sm(spec);
  qa::Measurements m = sm.make_measurements();
  m.outputs << 0.0, 0.0, 0.005, 0.0;
  std::size_t allocations = 0;
  double last = 0.0;
  {
    quatasc::test::AllocationCounter counter;
    for (int k = 0; k < 4000; ++k) {
      m.time = k * kH;
      sm.update(m);
      last = sm.commands()[0].reference();
    }
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0u);
  EXPECT_NE(last, 0.0);  // the references really moved
}

TEST(SearchPattern, TaskFileErrorsNameTheLineAndField) {
  EXPECT_EQ(
      error_of(
          spiral_task("    pattern: {spiral: {outputs: [x, wx], pitch: 0.0015, max_radius: 0.006, speed: 0.005}}\n")),
      "spiral.yaml:29: state 'search': pattern: output 'wx' is not a length; a search pattern moves two positions [m]");
  EXPECT_EQ(error_of(spiral_task(
                "    pattern: {spiral: {outputs: [x, z], pitch: 0.0015, max_radius: 0.006, speed: 0.005}}\n")),
            "spiral.yaml:29: state 'search': pattern: output 'z' must be in mode position in this state (the pattern "
            "moves its position reference)");
  EXPECT_EQ(error_of(spiral_task(
                "    pattern: {spiral: {outputs: [x, x], pitch: 0.0015, max_radius: 0.006, speed: 0.005}}\n")),
            "spiral.yaml:29: state 'search': pattern: the two outputs must differ");
  EXPECT_EQ(error_of(spiral_task(
                "    pattern: {spiral: {outputs: [x, q], pitch: 0.0015, max_radius: 0.006, speed: 0.005}}\n")),
            "spiral.yaml:29: state 'search': pattern: unknown output 'q'; outputs are [x, y, z, wx]");
  EXPECT_EQ(
      error_of(spiral_task("    pattern: {spiral: {outputs: [x], pitch: 0.0015, max_radius: 0.006, speed: 0.005}}\n")),
      "spiral.yaml:29: state 'search': pattern.spiral.outputs: needs two length outputs (the plane of the "
      "pattern), got 1");
  EXPECT_EQ(
      error_of(spiral_task("    pattern: {spiral: {outputs: [x, y], pitch: 1.5, max_radius: 0.006, speed: 0.005}}\n")),
      "spiral.yaml:29: state 'search': pattern.spiral.pitch: 1.5 m is beyond 0.1 m (SI units: m, m/s)");
  EXPECT_EQ(
      error_of(spiral_task("    pattern: {spiral: {outputs: [x, y], pitch: 0.0015, max_radius: -1, speed: 0.005}}\n")),
      "spiral.yaml:29: state 'search': pattern.spiral.max_radius: must be positive, got -1");
  EXPECT_EQ(error_of(spiral_task("    pattern: {spiral: {outputs: [x, y], pitch: 0.0015, max_radius: 0.006}}\n")),
            "spiral.yaml:29: state 'search': pattern.spiral: missing field 'speed'");
  EXPECT_EQ(error_of(spiral_task("    pattern: {zigzag: {outputs: [x, y]}}\n")),
            "spiral.yaml:29: state 'search': pattern: unknown key 'zigzag'; valid keys are [spiral]");
}
