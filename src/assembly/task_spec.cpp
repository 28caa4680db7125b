// The small behaviour of the plain task types: error text, orientation constructors,
// look-ups by name.

#include <quatasc/assembly/task_spec.hpp>

#include <quatasc/geometry/euler.hpp>

namespace quatasc::assembly {

namespace {

std::string prefix(const std::string& file, int line) {
  if (file.empty()) return line > 0 ? "line " + std::to_string(line) + ": " : std::string();
  return line > 0 ? file + ":" + std::to_string(line) + ": " : file + ": ";
}

}  // namespace

TaskFileError::TaskFileError(const std::string& file, int line, const std::string& message)
    : std::runtime_error(prefix(file, line) + message), file_(file), line_(line), message_(message) {}

OrientationSpec orientation_from_euler(geometry::EulerSequence sequence, const Eigen::Vector3d& angles) {
  OrientationSpec o;
  o.form = OrientationSpec::Form::kEuler;
  o.sequence = sequence;
  o.angles = angles;
  o.quaternion = geometry::euler_to_quaternion(sequence, angles);
  if (o.quaternion.w() < 0.0) o.quaternion.coeffs() = -o.quaternion.coeffs();
  return o;
}

OrientationSpec orientation_from_quaternion(const Eigen::Quaterniond& q) {
  OrientationSpec o;
  o.form = OrientationSpec::Form::kQuaternion;
  o.quaternion = q.normalized();
  if (o.quaternion.w() < 0.0) o.quaternion.coeffs() = -o.quaternion.coeffs();
  return o;
}

Eigen::Isometry3d PoseSpec::isometry() const {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = orientation.quaternion.toRotationMatrix();
  X.translation() = position;
  return X;
}

int TaskSpec::find_output(const std::string& n) const {
  for (std::size_t i = 0; i < outputs.size(); ++i)
    if (outputs[i].name == n) return static_cast<int>(i);
  return -1;
}

int TaskSpec::find_state(const std::string& n) const {
  for (std::size_t i = 0; i < states.size(); ++i)
    if (states[i].name == n) return static_cast<int>(i);
  return -1;
}

int TaskSpec::find_flag(const std::string& n) const {
  for (std::size_t i = 0; i < flags.size(); ++i)
    if (flags[i] == n) return static_cast<int>(i);
  return -1;
}

const PrimitiveSpec* TaskSpec::find_coordinate(const std::string& n) const {
  for (const auto* segment : {&chain.o1_f1, &chain.f1_f2, &chain.f2_o2}) {
    for (const PrimitiveSpec& p : *segment) {
      if (p.kind == chain::ElementKind::kFixed) continue;
      if (p.name == n) return &p;
      if (p.kind == chain::ElementKind::kEuler)
        for (const std::string& c : p.coordinates)
          if (c == n) return &p;
    }
  }
  return nullptr;
}

const PrimitiveSpec* TaskSpec::orientation_primitive() const {
  for (const auto* segment : {&chain.o1_f1, &chain.f1_f2, &chain.f2_o2})
    for (const PrimitiveSpec& p : *segment)
      if (p.kind == chain::ElementKind::kQuaternion || p.kind == chain::ElementKind::kEuler) return &p;
  return nullptr;
}

OutputQuantity TaskSpec::quantity(int output) const {
  const OutputSpec& o = outputs.at(static_cast<std::size_t>(output));
  switch (o.kind) {
    case task::OutputKind::kAngularVelocity: return OutputQuantity::kAngularVelocity;
    case task::OutputKind::kJointCoordinate: return OutputQuantity::kAngle;
    case task::OutputKind::kFeatureCoordinate: {
      const PrimitiveSpec* p = find_coordinate(o.coordinate);
      return p != nullptr && p->kind == chain::ElementKind::kTranslation ? OutputQuantity::kLength
                                                                         : OutputQuantity::kAngle;
    }
  }
  return OutputQuantity::kLength;
}

std::string TaskSpec::where(int line) const {
  std::string p = prefix(source_file, line);
  if (p.size() >= 2) p.resize(p.size() - 2);  // drop ": "
  return p;
}

const char* to_string(Terminal terminal) {
  switch (terminal) {
    case Terminal::kNone: return "none";
    case Terminal::kSuccess: return "success";
    case Terminal::kFailure: return "failure";
  }
  return "?";
}

const char* to_string(Action action) {
  switch (action) {
    case Action::kRelease: return "release";
    case Action::kTare: return "tare";
  }
  return "?";
}

}  // namespace quatasc::assembly
