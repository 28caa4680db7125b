#pragma once
// One function per submodule of quatasc (module.cpp calls them in layer order).

#include <pybind11/pybind11.h>

namespace quatasc::python {

void bind_geometry(pybind11::module_& m);        // geometry.cpp
void bind_robot(pybind11::module_& m);           // robot.cpp
void bind_qp(pybind11::module_& m);              // qp.cpp
void bind_chain_builders(pybind11::module_& m);  // chain_builders.cpp: ChainBuilder, TaskBuilder (in controller)
void bind_controller(pybind11::module_& m);      // controller.cpp
void bind_assembly(pybind11::module_& m);        // assembly.cpp

}  // namespace quatasc::python
