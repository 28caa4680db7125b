// The compiled extension quatasc._quatasc: submodules mirror the C++ layers (robot,
// geometry, qp, controller, assembly, study); quatasc/__init__.py re-exports them.
//
// Errors: a configuration error of the C++ library (a std::runtime_error such as
// TaskFileError, UrdfError or a .qp reader error, or a std::invalid_argument) reaches
// Python as ValueError with the C++ message unchanged ("file:line: field: what").

#include "bindings.hpp"

#include <quatasc/assembly/extension.hpp>

#include <pybind11/stl.h>

#include <stdexcept>

namespace py = pybind11;

PYBIND11_MODULE(_quatasc, m) {
  m.doc() = "quatasc: constraint-based robot task control (iTaSC) with quaternions; see docs/python_guide.md.";
  m.attr("__version__") = QUATASC_VERSION;

  // Local to this module: other pybind11 modules in the process keep their own mapping.
  py::register_local_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const py::builtin_exception& e) {
      e.set_error();  // py::value_error & co. derive from std::runtime_error: keep their type
    } catch (const std::runtime_error& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });

  auto geometry =
      m.def_submodule("geometry", "Quaternions [w, x, y, z] and Euler angles of the 12 sequences (intrinsic).");
  quatasc::python::bind_geometry(geometry);
  auto robot = m.def_submodule("robot", "Serial robot models from URDF: forward kinematics, Jacobian, inertia.");
  quatasc::python::bind_robot(robot);
  auto qp = m.def_submodule("qp", "The dense QP, .qp files and the solver backends.");
  quatasc::python::bind_qp(qp);
  auto controller = m.def_submodule("controller", "The per-sample controller (kinematics, loop closure, rows, QP).");
  quatasc::python::bind_chain_builders(controller);
  quatasc::python::bind_controller(controller);
  auto assembly = m.def_submodule("assembly", "The simulated e-stop assembly: run one, compare a sweep.");
  quatasc::python::bind_assembly(assembly);
  // Extensions (docs/extending.md#extensions): loaded into this module's registries, so that
  // every submodule's name lists, checks and messages see them.
  m.def(
      "load_extension",
      [](const std::string& path) {
        const quatasc::assembly::Extension e = quatasc::assembly::load_extension(path);
        py::dict added;
        added["path"] = e.path;
        added["backends"] = e.backends;
        added["weightings"] = e.weightings;
        added["criteria"] = e.criteria;
        added["output_modes"] = e.output_modes;
        return added;
      },
      py::arg("path"),
      "Loads a quatasc extension (a shared library built with CMake's quatasc_add_extension()) and "
      "returns what it added: {'path', 'backends', 'weightings', 'criteria', 'output_modes'} (lists of "
      "names). Its names are then found by qp.backend_names(), controller.weighting_names(), "
      "criterion_names(), output_mode_names(), task files, study.Sweep and every message. Loading the "
      "same file again returns the same. ValueError naming the file when it cannot be loaded, is no "
      "extension, is of another quatasc version, or registers nothing or a name already taken. Call "
      "it before runs start (not while study.run() runs on other threads).");
  m.def(
      "loaded_extensions",
      [] {
        py::list out;
        for (const quatasc::assembly::Extension& e : quatasc::assembly::loaded_extensions()) out.append(e.path);
        return out;
      },
      "The paths of the extensions loaded so far, in load order.");

  auto study = m.def_submodule("study",
                               "Sweeps of solvers x resolutions x representations x seeds, their statistics "
                               "and reports: Sweep, RunPolicy, run, write_report.");
  quatasc::python::bind_study(study);
}
