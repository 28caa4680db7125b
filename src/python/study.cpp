// quatasc.study: the study layer (quatasc::study) — Sweep, RunPolicy, run, write_report and
// the typed results. The runs execute in threads of this process (no fork inside the
// interpreter) with the GIL released; results are the library's own types, and
// Results.to_dict() is compare.json's object built from the same records the JSON writer
// prints (no JSON text in between).

#include "bindings.hpp"

#include <quatasc/study/study.hpp>

#include <pybind11/stl.h>

#include <cmath>

#include <optional>

namespace quatasc::python {

namespace py = pybind11;

namespace {

struct ToPython {
  py::object operator()(std::monostate) const { return py::none(); }
  py::object operator()(bool b) const { return py::bool_(b); }
  py::object operator()(std::int64_t v) const { return py::int_(v); }
  py::object operator()(std::uint64_t v) const { return py::int_(v); }
  py::object operator()(const study::Number& n) const {
    const double v = study::shown(n);
    return std::isfinite(v) ? py::object(py::float_(v)) : py::object(py::none());
  }
  py::object operator()(const std::string& s) const { return py::str(s); }
  py::object operator()(const std::pair<study::Number, study::Number>& i) const {
    py::list l;
    l.append((*this)(i.first));
    l.append((*this)(i.second));
    return std::move(l);
  }
};

py::dict to_dict(const study::Record& record) {
  py::dict d;
  for (const study::Field& f : record) d[py::str(f.key)] = std::visit(ToPython{}, f.value);
  return d;
}

template <typename T, typename F>
py::list records(const std::vector<T>& items, F&& record_of) {
  py::list out;
  for (const T& item : items) out.append(to_dict(record_of(item)));
  return out;
}

}  // namespace

StudyRecords study_records(const study::Results& r) {
  StudyRecords out;
  out.cells = records(r.cells, [](const study::Cell& c) { return study::cell_record(c); });
  out.paired = records(r.paired, [](const study::PairedComparison& p) { return study::paired_record(p); });
  out.runs = records(r.runs, [&r](const study::Run& run) { return study::run_record(run, r.joints); });
  return out;
}

study::Results run_study(const study::Sweep& sweep, study::RunPolicy policy) {
  policy.execution = study::Execution::kThreads;  // never fork() inside the interpreter
  py::gil_scoped_release release;
  return study::run(sweep, policy);
}

void bind_study(py::module_& m) {
  py::class_<study::Sweep>(m, "Sweep",
                           "What a study sweeps: solvers x resolutions (weightings and criteria) x representations "
                           "x seeds on one task. Sweep.standard(): the shipped task and the standard axes.")
      .def(py::init<>())
      .def_static("standard", &study::Sweep::standard,
                  "The shipped task, every backend, weighting and criterion "
                  "(but kinetic_energy), the standard representations; 2 seeds.")
      .def_readwrite("task_file", &study::Sweep::task_file, "task file (YAML)")
      .def_readwrite("solvers", &study::Sweep::solvers, "QP backends")
      .def_readwrite("resolutions", &study::Sweep::resolutions, "weightings M and redundancy criteria")
      .def_readwrite("representations", &study::Sweep::representations, "orientation representations")
      .def_readwrite("seeds", &study::Sweep::seeds, "draws per cell (1..100000)")
      .def_readwrite("first_seed", &study::Sweep::first_seed, "the first draw's seed")
      .def_readwrite("uncertainty_scale", &study::Sweep::uncertainty_scale, "every drawn range times this (>= 0)")
      .def("validate", &study::Sweep::validate,
           "Raises ValueError naming the field and the valid choices ('solvers: unknown value ...').")
      .def("__repr__", [](const study::Sweep& s) {
        return "<quatasc.study.Sweep " + std::to_string(s.solvers.size()) + " solvers x " +
               std::to_string(s.resolutions.size()) + " resolutions x " + std::to_string(s.representations.size()) +
               " representations x " + std::to_string(s.seeds) + " seeds>";
      });
  py::class_<study::RunPolicy>(m, "RunPolicy",
                               "How a sweep runs (threads of this process; none of it changes a result).")
      .def(py::init<>())
      .def_readwrite("jobs", &study::RunPolicy::jobs, "concurrent runs (0: one per hardware thread)")
      .def_readwrite("shard_index", &study::RunPolicy::shard_index)
      .def_readwrite("shard_count", &study::RunPolicy::shard_count)
      .def_readwrite("trace_dir", &study::RunPolicy::trace_dir,
                     "where the trace runs write <representation>/log.csv ('' : none)")
      .def_readwrite("progress", &study::RunPolicy::progress, "a progress line on stderr");
  py::class_<study::Run>(m, "Run", "One run: compare.csv's row.")
      .def_readonly("index", &study::Run::index)
      .def_readonly("solver", &study::Run::solver)
      .def_readonly("resolution", &study::Run::resolution)
      .def_readonly("representation", &study::Run::representation)
      .def_readonly("seed", &study::Run::seed)
      .def_readonly("uncertainty_scale", &study::Run::uncertainty_scale)
      .def_readonly("success", &study::Run::success)
      .def_readonly("reason", &study::Run::reason)
      .def_readonly("motion_joint", &study::Run::motion_joint)
      .def("metric", &study::Run::metric, py::arg("name"), "A compare.csv metric of the run.");
  py::class_<study::Cell>(m, "Cell", "One solver x resolution x representation over its draws.")
      .def_readonly("solver", &study::Cell::solver)
      .def_readonly("resolution", &study::Cell::resolution)
      .def_readonly("representation", &study::Cell::representation)
      .def_readonly("runs", &study::Cell::runs)
      .def_readonly("successes", &study::Cell::successes)
      .def_readonly("success_rate", &study::Cell::success_rate)
      .def_property_readonly("success_ci",
                             [](const study::Cell& c) { return py::make_tuple(c.success_ci.lo, c.success_ci.hi); })
      .def_readonly("window_runs", &study::Cell::window_runs)
      .def_readonly("failures", &study::Cell::failures)
      .def_readonly("qp_not_solved", &study::Cell::qp_not_solved)
      .def("metric", &study::Cell::metric, py::arg("name"),
           "The median of a metric over the cell's successful runs (nan: none).")
      .def("__repr__", [](const study::Cell& c) {
        return "<quatasc.study.Cell " + c.solver + "/" + c.resolution + "/" + c.representation + " " +
               std::to_string(c.successes) + "/" + std::to_string(c.runs) + ">";
      });
  py::class_<study::PairedComparison>(m, "PairedComparison", "b - a of two cells that differ in one factor.")
      .def_readonly("factor", &study::PairedComparison::factor)
      .def_readonly("a", &study::PairedComparison::a)
      .def_readonly("b", &study::PairedComparison::b)
      .def_readonly("solver", &study::PairedComparison::solver)
      .def_readonly("resolution", &study::PairedComparison::resolution)
      .def_readonly("representation", &study::PairedComparison::representation)
      .def_readonly("metric", &study::PairedComparison::metric)
      .def_readonly("n", &study::PairedComparison::n)
      .def_readonly("median_difference", &study::PairedComparison::median_difference)
      .def_readonly("hodges_lehmann", &study::PairedComparison::hodges_lehmann)
      .def_property_readonly("ci", [](const study::PairedComparison& p) { return py::make_tuple(p.ci.lo, p.ci.hi); })
      .def_readonly("p_value", &study::PairedComparison::p_value);
  py::class_<study::Results>(m, "Results", "A sweep's runs, cells and paired comparisons.")
      .def_readonly("provenance", &study::Results::provenance)
      .def_readonly("joints", &study::Results::joints)
      .def_readonly("runs", &study::Results::runs)
      .def_readonly("cells", &study::Results::cells)
      .def_readonly("paired", &study::Results::paired)
      .def_readonly("trace_dir", &study::Results::trace_dir)
      .def(
          "to_dict",
          [](const study::Results& r) {
            const StudyRecords rec = study_records(r);
            py::dict d;
            d["provenance"] = r.provenance;
            d["cells"] = rec.cells;
            d["paired"] = rec.paired;
            d["runs"] = rec.runs;
            return d;
          },
          "compare.json's object: provenance, cells, paired, runs.");

  m.def(
      "run",
      [](const study::Sweep& sweep, const std::optional<study::RunPolicy>& policy) {
        return run_study(sweep, policy.value_or(study::RunPolicy{}));
      },
      py::arg("sweep"), py::arg("policy") = py::none(),
      "Runs the sweep (validated first) in threads of this process; releases the GIL.");
  m.def(
      "write_report",
      [](const study::Results& r, const std::string& out_dir) {
        py::gil_scoped_release release;
        study::write_report(r, out_dir);
      },
      py::arg("results"), py::arg("out_dir"), "Writes compare.csv, compare.md, compare.json and the plots.");
}

}  // namespace quatasc::python
