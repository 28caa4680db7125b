// quatasc.robot: a serial robot from URDF (robot/urdf.hpp), its forward kinematics,
// geometric Jacobian and joint-space inertia (robot/robot_model.hpp).
//
// q is copied into an Eigen::VectorXd (n values): the C++ functions take one. Results are
// new arrays (the Jacobian and M without a copy: the Eigen result is handed to numpy).

#include "bindings.hpp"
#include "numpy_args.hpp"

#include <quatasc/robot/robot_model.hpp>
#include <quatasc/robot/urdf.hpp>

#include <pybind11/stl.h>

#include <memory>

namespace quatasc::python {

namespace {

using robot::RobotModel;

Eigen::VectorXd joint_vector(const RobotModel& model, py::handle q) {
  py::array_t<double> keep;
  return vector_arg(q, "q", model.dof(), keep);
}

// Loads without the GIL, then issues one UserWarning per warning of the load (with the GIL:
// a warning filter set to "error" raises here, as Python code expects).
template <class Load>
std::shared_ptr<RobotModel> load_and_warn(bool strict, const Load& load) {
  std::vector<std::string> warnings;
  robot::UrdfOptions options;
  options.strict = strict;
  options.warnings = &warnings;
  std::shared_ptr<RobotModel> model;
  {
    py::gil_scoped_release unlocked;
    model = std::make_shared<RobotModel>(load(options));
  }
  for (const std::string& w : warnings)
    if (PyErr_WarnEx(PyExc_UserWarning, w.c_str(), 1) != 0) throw py::error_already_set();
  return model;
}

}  // namespace

void bind_robot(py::module_& m) {
  py::class_<RobotModel, std::shared_ptr<RobotModel>>(
      m, "RobotModel", "A serial chain of moving joints from a base link to a tip link (constant after loading).")
      .def_property_readonly("dof", &RobotModel::dof, "Number of moving joints n.")
      .def_property_readonly(
          "joint_names",
          [](const RobotModel& r) {
            std::vector<std::string> names;
            for (const auto& j : r.joints) names.push_back(j.name);
            return names;
          },
          "URDF names of the moving joints, base to tip.")
      .def_property_readonly(
          "lower_limits", [](const RobotModel& r) { return copy_vector(r.lower_limits()); },
          "Position limits [rad or m]; -1e300 for a continuous joint.")
      .def_property_readonly(
          "upper_limits", [](const RobotModel& r) { return copy_vector(r.upper_limits()); },
          "Position limits [rad or m]; 1e300 for a continuous joint.")
      .def_property_readonly(
          "velocity_limits", [](const RobotModel& r) { return copy_vector(r.velocity_limits()); },
          "Velocity limits [rad/s or m/s]; 1e300 where the URDF gives none.")
      .def_property_readonly(
          "effort_limits", [](const RobotModel& r) { return copy_vector(r.effort_limits()); },
          "Effort limits [N m or N]; 1e300 where the URDF gives none.")
      .def_readonly("name", &RobotModel::name, "Robot name from the URDF.")
      .def_readonly("base_link", &RobotModel::base_link, "Frame B of every base-frame result.")
      .def_readonly("tip_link", &RobotModel::tip_link, "Frame T of forward_kinematics and jacobian.")
      .def_readonly("source_file", &RobotModel::source_file)
      .def("__repr__", [](const RobotModel& r) {
        return "<quatasc.robot.RobotModel '" + r.name + "' " + r.base_link + " -> " + r.tip_link + ", " +
               std::to_string(r.dof()) + " joints>";
      });

  m.def(
      "load_urdf",
      [](const std::string& file, const std::string& base_link, const std::string& tip_link, bool strict) {
        return load_and_warn(strict, [&](const robot::UrdfOptions& options) {
          return robot::load_urdf(file, base_link, tip_link, options);
        });
      },
      py::arg("file"), py::arg("base_link"), py::arg("tip_link"), py::kw_only(), py::arg("strict") = false,
      "Loads the serial chain base_link -> tip_link of a URDF file (revolute, continuous, prismatic, fixed "
      "joints). An inertia that breaks the triangle inequality (as published robot descriptions often carry) "
      "loads with a UserWarning 'file:line: link ...' naming the link; strict=True refuses it. ValueError "
      "'file:line: ...' for a file that cannot be used (a negative mass or NaN always).");
  m.def(
      "load_urdf_string",
      [](const std::string& xml, const std::string& base_link, const std::string& tip_link, bool strict) {
        return load_and_warn(strict, [&](const robot::UrdfOptions& options) {
          return robot::load_urdf_string(xml, base_link, tip_link, "<string>", options);
        });
      },
      py::arg("xml"), py::arg("base_link"), py::arg("tip_link"), py::kw_only(), py::arg("strict") = false,
      "The same from URDF text.");
  m.def(
      "forward_kinematics",
      [](const RobotModel& model, py::handle q) {
        return pose_to_array(robot::forward_kinematics(model, joint_vector(model, q)));
      },
      py::arg("model"), py::arg("q"), "Tip pose X_BT in the base frame as a 4x4 homogeneous matrix [m].");
  m.def(
      "jacobian", [](const RobotModel& model, py::handle q) { return robot::jacobian(model, joint_vector(model, q)); },
      py::arg("model"), py::arg("q"),
      "6 x n geometric Jacobian [linear; angular] in the base frame, reference point at the tip: "
      "(v_tip; omega) = J qdot.");
  m.def(
      "inertia_matrix",
      [](const RobotModel& model, py::handle q) { return robot::inertia_matrix(model, joint_vector(model, q)); },
      py::arg("model"), py::arg("q"), "n x n joint-space inertia matrix M(q): kinetic energy 1/2 qdot^T M qdot.");
  m.def(
      "link_poses",
      [](const RobotModel& model, py::handle q) {
        py::list out;
        for (const auto& X : robot::link_poses(model, joint_vector(model, q))) out.append(pose_to_array(X));
        return out;
      },
      py::arg("model"), py::arg("q"), "Pose (4x4) of every moving joint's frame in the base frame.");
}

}  // namespace quatasc::python
