// quatasc.controller.ChainBuilder / TaskBuilder: a feature chain and a task built in code
// (chain/feature_chain.hpp, task/task.hpp), for Controller(model, task, ...). Every method
// checks its input and raises ValueError with the C++ message naming the element; the
// builder methods return the builder, so calls chain as in C++.

#include "bindings.hpp"
#include "numpy_args.hpp"

#include <quatasc/chain/feature_chain.hpp>
#include <quatasc/task/task.hpp>

#include <pybind11/stl.h>

namespace quatasc::python {

namespace {

// An axis: "x" | "y" | "z" or a 3-vector (normalised by the builder).
Eigen::Vector3d axis_arg(py::handle object) {
  if (py::isinstance<py::str>(object)) {
    const std::string a = object.cast<std::string>();
    if (a == "x") return Eigen::Vector3d::UnitX();
    if (a == "y") return Eigen::Vector3d::UnitY();
    if (a == "z") return Eigen::Vector3d::UnitZ();
    throw py::value_error("axis: expected 'x', 'y', 'z' or a 3-vector, got '" + a + "'");
  }
  py::array_t<double> keep;
  return vector_arg(object, "axis", 3, keep);
}

chain::Role role_arg(const std::string& role) {
  if (role == "feature") return chain::Role::kFeature;
  if (role == "constant") return chain::Role::kConstant;
  throw py::value_error("role: expected 'feature' or 'constant', got '" + role + "'");
}

chain::Representation representation_arg(const std::string& r) {
  if (r == "quaternion") return chain::Representation::kQuaternion;
  if (r == "euler") return chain::Representation::kEuler;
  throw py::value_error("representation: expected 'quaternion' or 'euler', got '" + r + "'");
}

// A builder method returns the builder itself: pybind11 hands back the same Python object.
constexpr py::return_value_policy kReturnsBuilder = py::return_value_policy::reference_internal;

// FeatureChain and ChainBuilder (chain/feature_chain.hpp).
void bind_chain(py::module_& m) {
  using chain::ChainBuilder;
  using chain::FeatureChain;
  py::class_<FeatureChain>(m, "FeatureChain", "A compiled feature chain o1 -> f1 -> f2 -> o2 (ChainBuilder.build()).")
      .def_property_readonly("scalar_names", &FeatureChain::scalar_names, "Scalar feature coordinates, chain order.")
      .def_property_readonly("velocity_names", &FeatureChain::velocity_names)
      .def_property_readonly("num_velocities", &FeatureChain::num_velocities, "Columns of J_f.");

  py::class_<ChainBuilder>(m, "ChainBuilder",
                           "Builds a feature chain element by element from o1 to o2 (chain/feature_chain.hpp). "
                           "Poses are 4x4 arrays, quaternions [w, x, y, z], axes 'x' | 'y' | 'z' or 3-vectors, "
                           "role 'feature' (a coordinate of chi_f) or 'constant'.")
      .def(py::init<>())
      .def(
          "world_to_o1",
          [](ChainBuilder& b, py::handle X) -> ChainBuilder& { return b.world_to_o1(pose_arg(X, "X_W_o1")); },
          py::arg("X_W_o1"), kReturnsBuilder, "Pose of o1 in the world (default identity).")
      .def(
          "fixed",
          [](ChainBuilder& b, std::string name, py::handle X) -> ChainBuilder& {
            return b.fixed(std::move(name), pose_arg(X, "X"));
          },
          py::arg("name"), py::arg("X"), kReturnsBuilder, "A fixed transformation (pose of the next frame).")
      .def(
          "translation",
          [](ChainBuilder& b, std::string name, py::handle axis, const std::string& role, double value)
              -> ChainBuilder& { return b.translation(std::move(name), axis_arg(axis), role_arg(role), value); },
          py::arg("name"), py::arg("axis"), py::arg("role") = "feature", py::arg("value") = 0.0, kReturnsBuilder,
          "Translation along an axis of the current frame; value [m].")
      .def(
          "rotation",
          [](ChainBuilder& b, std::string name, py::handle axis, const std::string& role, double value)
              -> ChainBuilder& { return b.rotation(std::move(name), axis_arg(axis), role_arg(role), value); },
          py::arg("name"), py::arg("axis"), py::arg("role") = "feature", py::arg("value") = 0.0, kReturnsBuilder,
          "Rotation about an axis through the current origin; value [rad].")
      .def(
          "quaternion",
          [](ChainBuilder& b, std::string name, const std::string& role, py::handle Q) -> ChainBuilder& {
            const Eigen::Quaterniond q = Q.is_none() ? Eigen::Quaterniond::Identity() : quaternion_arg(Q, "Q");
            return b.quaternion(std::move(name), role_arg(role), q);
          },
          py::arg("name"), py::arg("role") = "feature", py::arg("Q") = py::none(), kReturnsBuilder,
          "A quaternion transformation (3 DOF, eq. 3), initial value Q.")
      .def(
          "euler",
          [](ChainBuilder& b, std::string name, py::handle sequence, py::handle angles, const std::string& role,
             std::array<std::string, 3> angle_names) -> ChainBuilder& {
            py::array_t<double> keep;
            return b.euler(std::move(name), sequence_arg(sequence), vector_arg(angles, "angles", 3, keep),
                           role_arg(role), std::move(angle_names));
          },
          py::arg("name"), py::arg("sequence"), py::arg("angles"), py::arg("role") = "feature",
          py::arg("angle_names") = std::array<std::string, 3>{}, kReturnsBuilder,
          "An Euler triple (intrinsic) with initial angles [rad]; runs as one quaternion, or as three rotations "
          "when built with representation='euler'.")
      .def("frame_f1", &ChainBuilder::frame_f1, kReturnsBuilder, "Marks the frame so far as f1.")
      .def("frame_f2", &ChainBuilder::frame_f2, kReturnsBuilder, "Marks the frame so far as f2.")
      .def(
          "build", [](const ChainBuilder& b, const std::string& r) { return b.build(representation_arg(r)); },
          py::arg("representation") = "quaternion", "Compiles the chain ('quaternion' or 'euler').");
}

// Task and TaskBuilder (task/task.hpp).
void bind_task(py::module_& m) {
  using task::Task;
  using task::TaskBuilder;
  py::class_<Task>(m, "Task", "A compiled task: chain, outputs, robot base, grasp, sensor (TaskBuilder.build()).")
      .def_property_readonly("num_outputs", &Task::num_outputs)
      .def_property_readonly("num_joints", &Task::num_joints)
      .def_property_readonly("output_names", [](const Task& t) {
        std::vector<std::string> names;
        for (const auto& o : t.outputs()) names.push_back(o.name);
        return names;
      });

  py::class_<TaskBuilder>(m, "TaskBuilder",
                          "Outputs on a feature chain for a robot of num_joints joints (task/task.hpp).")
      .def(py::init<chain::FeatureChain, int>(), py::arg("chain"), py::arg("num_joints"))
      .def(
          "robot_base",
          [](TaskBuilder& b, py::handle X) -> TaskBuilder& { return b.robot_base(pose_arg(X, "X_W_base")); },
          py::arg("X_W_base"), kReturnsBuilder, "Pose of the robot base in the world.")
      .def(
          "grasp", [](TaskBuilder& b, py::handle X) -> TaskBuilder& { return b.grasp(pose_arg(X, "X_flange_o2")); },
          py::arg("X_flange_o2"), kReturnsBuilder, "Pose of o2 in the robot's tip (flange) frame.")
      .def(
          "sensor",
          [](TaskBuilder& b, py::handle X) -> TaskBuilder& { return b.sensor(pose_arg(X, "X_flange_sensor")); },
          py::arg("X_flange_sensor"), kReturnsBuilder, "Pose of the F/T sensor frame in the flange frame.")
      .def("feature_output", &TaskBuilder::feature_output, py::arg("name"), py::arg("coordinate"), kReturnsBuilder,
           "An output y = a scalar feature coordinate of the chain.")
      .def("joint_output", &TaskBuilder::joint_output, py::arg("name"), py::arg("joint"), kReturnsBuilder,
           "An output y = q[joint].")
      .def(
          "angular_velocity_output",
          [](TaskBuilder& b, std::string name, const std::string& element, const std::string& axis) -> TaskBuilder& {
            return b.angular_velocity_output(std::move(name), element, axis);
          },
          py::arg("name"), py::arg("element"), py::arg("axis"), kReturnsBuilder,
          "An output ydot = omega_axis ('x' | 'y' | 'z') of an orientation element, in its local axes (eq. 10).")
      .def("build", &TaskBuilder::build, "Compiles the task.");
}

}  // namespace

void bind_chain_builders(py::module_& m) {
  bind_chain(m);
  bind_task(m);
}

}  // namespace quatasc::python
