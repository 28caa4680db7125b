#pragma once
// One function per submodule of quatasc (module.cpp calls them in layer order).

#include <pybind11/pybind11.h>

#include <quatasc/study/run.hpp>

namespace quatasc::python {

void bind_geometry(pybind11::module_& m);        // geometry.cpp
void bind_robot(pybind11::module_& m);           // robot.cpp
void bind_qp(pybind11::module_& m);              // qp.cpp
void bind_chain_builders(pybind11::module_& m);  // chain_builders.cpp: ChainBuilder, TaskBuilder (in controller)
void bind_controller(pybind11::module_& m);      // controller.cpp
void bind_assembly(pybind11::module_& m);        // assembly.cpp
void bind_study(pybind11::module_& m);           // study.cpp

// study.cpp's pieces that assembly.compare (assembly.cpp) wraps.
struct StudyRecords {
  pybind11::list cells, paired, runs;  // compare.json's lists, as dicts
};
StudyRecords study_records(const study::Results& results);
/// study::run in threads, the GIL released.
study::Results run_study(const study::Sweep& sweep, study::RunPolicy policy);

}  // namespace quatasc::python
