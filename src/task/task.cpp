/// \file
/// Task model and TaskBuilder (configuration time: may allocate, throws on bad data).

#include <quatasc/task/output_modes.hpp>
#include <quatasc/task/task.hpp>

#include <stdexcept>

namespace quatasc::task {

namespace {

std::string join(const std::vector<std::string>& names) {
  std::string out = "[";
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i > 0) out += ", ";
    out += names[i];
  }
  return out + "]";
}

bool is_rigid(const Eigen::Isometry3d& X) {
  const Eigen::Matrix3d& R = X.linear();
  return X.matrix().allFinite() && (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-6 &&
         R.determinant() > 0.0;
}

}  // namespace

const char* to_string(OutputKind kind) {
  switch (kind) {
    case OutputKind::kFeatureCoordinate: return "feature_coordinate";
    case OutputKind::kJointCoordinate: return "joint_coordinate";
    case OutputKind::kAngularVelocity: return "angular_velocity";
  }
  return "?";
}

const char* to_string(ControlMode mode) {
  return static_cast<int>(mode) < output_mode_count() ? output_mode(mode).name.c_str() : "?";
}

// ---------------------------------------------------------------------------------------
// Task

int Task::find_output(std::string_view name) const {
  for (std::size_t i = 0; i < outputs_.size(); ++i) {
    if (outputs_[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

int Task::output_index(std::string_view name) const {
  const int i = find_output(name);
  if (i < 0) {
    std::vector<std::string> names;
    for (const Output& o : outputs_) names.push_back(o.name);
    throw std::invalid_argument("task: unknown output '" + std::string(name) + "'; outputs are " + join(names));
  }
  return i;
}

int Task::group_index(std::string_view element_name) const {
  for (std::size_t g = 0; g < groups_.size(); ++g) {
    if (groups_[g].element_name == element_name) return static_cast<int>(g);
  }
  std::vector<std::string> names;
  for (const OrientationGroup& g : groups_) names.push_back(g.element_name);
  throw std::invalid_argument("task: '" + std::string(element_name) +
                              "' has no angular velocity outputs; orientation groups are " + join(names));
}

bool Task::supports(int output, ControlMode mode) const {
  if (output < 0 || output >= num_outputs()) return false;
  return mode_applies(mode, outputs_[static_cast<std::size_t>(output)]);
}

void Task::check_mode(int output, ControlMode mode) const {
  if (output < 0 || output >= num_outputs()) {
    throw std::invalid_argument("task: output index " + std::to_string(output) + " out of range (" +
                                std::to_string(num_outputs()) + " outputs)");
  }
  if (supports(output, mode)) return;
  std::vector<std::string> modes;
  for (int m = 0; m < output_mode_count(); ++m)
    if (supports(output, static_cast<ControlMode>(m))) modes.push_back(to_string(static_cast<ControlMode>(m)));
  const Output& o = outputs_[static_cast<std::size_t>(output)];
  throw std::invalid_argument("task: output '" + o.name + "' (" + to_string(o.kind) + ") cannot be " + to_string(mode) +
                              " controlled; its modes are " + join(modes));
}

// ---------------------------------------------------------------------------------------
// TaskBuilder

TaskBuilder::TaskBuilder(chain::FeatureChain chain, int num_joints) {
  if (chain.num_velocities() != 6) {
    throw std::invalid_argument("task: the feature chain has " + std::to_string(chain.num_velocities()) +
                                " feature velocities; iTaSC inverts J_f, so it needs exactly 6");
  }
  if (num_joints <= 0) throw std::invalid_argument("task: number of robot joints must be positive");
  task_.chain_ = std::move(chain);
  task_.num_joints_ = num_joints;
}

TaskBuilder& TaskBuilder::robot_base(const Eigen::Isometry3d& X_W_base) {
  if (!is_rigid(X_W_base)) throw std::invalid_argument("task: robot base pose X_W_base is not a rigid transformation");
  task_.X_W_base_ = X_W_base;
  return *this;
}

TaskBuilder& TaskBuilder::grasp(const Eigen::Isometry3d& X_flange_o2) {
  if (!is_rigid(X_flange_o2)) throw std::invalid_argument("task: grasp X_flange_o2 is not a rigid transformation");
  task_.X_flange_o2_ = X_flange_o2;
  return *this;
}

TaskBuilder& TaskBuilder::sensor(const Eigen::Isometry3d& X_flange_sensor) {
  if (!is_rigid(X_flange_sensor)) {
    throw std::invalid_argument("task: sensor pose X_flange_sensor is not a rigid transformation");
  }
  task_.X_flange_sensor_ = X_flange_sensor;
  return *this;
}

TaskBuilder& TaskBuilder::settings(const TaskSettings& settings) {
  if (!(settings.singular_value_threshold >= 0.0) || !(settings.damping >= 0.0) ||
      !(settings.loop_closure.tolerance > 0.0) || settings.loop_closure.max_iterations < 1) {
    throw std::invalid_argument(
        "task: settings: thresholds and damping must be >= 0, tolerance > 0, "
        "max_iterations >= 1");
  }
  task_.settings_ = settings;
  return *this;
}

std::string TaskBuilder::describe(const std::string& name) const {
  return "task output #" + std::to_string(task_.outputs_.size()) + " '" + name + "'";
}

void TaskBuilder::check_new_name(const std::string& name) const {
  if (name.empty()) throw std::invalid_argument(describe(name) + ": name is empty");
  if (task_.find_output(name) >= 0) throw std::invalid_argument(describe(name) + ": name is already used");
}

TaskBuilder& TaskBuilder::feature_output(std::string name, std::string_view coordinate) {
  check_new_name(name);
  const chain::FeatureChain& chain = task_.chain_;
  const int s = chain.find_scalar(coordinate);
  if (s < 0) {
    throw std::invalid_argument(describe(name) + ": unknown feature coordinate '" + std::string(coordinate) +
                                "'; scalar feature coordinates are " + join(chain.scalar_names()) +
                                " (an orientation element takes angular_velocity outputs)");
  }
  const chain::Primitive& p = chain.primitives()[static_cast<std::size_t>(chain.scalar_primitive(s))];
  Output o;
  o.name = std::move(name);
  o.kind = OutputKind::kFeatureCoordinate;
  o.index = s;
  o.velocity_index = p.velocity_index;
  o.translational = p.type == chain::ElementKind::kTranslation;
  task_.outputs_.push_back(std::move(o));
  return *this;
}

TaskBuilder& TaskBuilder::joint_output(std::string name, int joint) {
  check_new_name(name);
  if (joint < 0 || joint >= task_.num_joints_) {
    throw std::invalid_argument(describe(name) + ": joint index " + std::to_string(joint) + " out of range [0, " +
                                std::to_string(task_.num_joints_ - 1) + "]");
  }
  Output o;
  o.name = std::move(name);
  o.kind = OutputKind::kJointCoordinate;
  o.index = joint;
  task_.outputs_.push_back(std::move(o));
  return *this;
}

TaskBuilder& TaskBuilder::angular_velocity_output(std::string name, std::string_view element, int axis) {
  check_new_name(name);
  const chain::FeatureChain& chain = task_.chain_;
  const int e = chain.find_element(element);
  if (e < 0 || !chain.elements()[static_cast<std::size_t>(e)].is_feature_orientation()) {
    std::vector<std::string> names;
    for (const chain::Element& el : chain.elements()) {
      if (el.is_feature_orientation()) names.push_back(el.name);
    }
    throw std::invalid_argument(describe(name) + ": '" + std::string(element) +
                                "' is not a feature orientation element (quaternion or Euler triple); they are " +
                                join(names));
  }
  if (axis < 0 || axis > 2) {
    throw std::invalid_argument(describe(name) + ": axis " + std::to_string(axis) + " not in {0, 1, 2} (x, y, z)");
  }
  int g = -1;
  for (std::size_t i = 0; i < task_.groups_.size(); ++i) {
    if (task_.groups_[i].element == e) g = static_cast<int>(i);
  }
  if (g < 0) {
    const chain::Element& el = chain.elements()[static_cast<std::size_t>(e)];
    OrientationGroup group;
    group.element_name = el.name;
    group.element = e;
    group.euler_coordinates = el.num_primitives == 3;
    group.declared_as_euler = el.kind == chain::ElementKind::kEuler;
    group.sequence = el.sequence;
    group.velocity_index = chain.primitives()[static_cast<std::size_t>(el.first_primitive)].velocity_index;
    task_.groups_.push_back(group);
    g = static_cast<int>(task_.groups_.size()) - 1;
  }
  OrientationGroup& group = task_.groups_[static_cast<std::size_t>(g)];
  if (group.output_of_axis[static_cast<std::size_t>(axis)] >= 0) {
    throw std::invalid_argument(
        describe(name) + ": axis " + "xyz"[axis] + " of '" + group.element_name + "' is already output '" +
        task_.outputs_[static_cast<std::size_t>(group.output_of_axis[static_cast<std::size_t>(axis)])].name + "'");
  }
  group.output_of_axis[static_cast<std::size_t>(axis)] = task_.num_outputs();
  Output o;
  o.name = std::move(name);
  o.kind = OutputKind::kAngularVelocity;
  o.index = g;
  o.axis = axis;
  o.velocity_index = group.velocity_index;
  task_.outputs_.push_back(std::move(o));
  return *this;
}

TaskBuilder& TaskBuilder::angular_velocity_output(std::string name, std::string_view element, std::string_view axis) {
  int a = -1;
  if (axis == "x" || axis == "X") a = 0;
  if (axis == "y" || axis == "Y") a = 1;
  if (axis == "z" || axis == "Z") a = 2;
  if (a < 0) {
    throw std::invalid_argument(describe(name) + ": axis '" + std::string(axis) + "' is not one of [x, y, z]");
  }
  return angular_velocity_output(std::move(name), element, a);
}

Task TaskBuilder::build() const {
  if (task_.outputs_.empty()) throw std::invalid_argument("task: no outputs declared");
  // The table of output modes is made on first use: here, at configuration, so that the
  // loop's set_mode() and update_rates() only read it.
  (void)output_mode_count();
  return task_;
}

}  // namespace quatasc::task
