// quatasc.assembly: run(...) one simulated e-stop assembly (assembly/runner.hpp) and
// compare(...) a sweep (a thin wrapper over quatasc.study, the code of `quatasc-bench compare`).
//
// The results are those of the programs, not re-derived here: `summary` is summary.json
// (assembly::to_json, parsed), `log` holds log.csv's columns as arrays (the runner's own
// log, at full precision), and compare's cells / paired / runs are compare.json's objects
// (study::Record, the records the JSON writer prints). Both calls release the GIL while they run.

#include "bindings.hpp"
#include "numpy_args.hpp"

#include <quatasc/assembly/fault_injection.hpp>
#include <quatasc/assembly/repetition_report.hpp>
#include <quatasc/assembly/run_log.hpp>
#include <quatasc/assembly/runner.hpp>
#include <quatasc/assembly/task_compiler.hpp>
#include <quatasc/controller/weighting_registry.hpp>
#include <quatasc/solvers/registry/registry.hpp>

#include <quatasc/study/study.hpp>

#include <pybind11/stl.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <optional>
#include <thread>

namespace quatasc::python {

namespace {

namespace fs = std::filesystem;

struct RunResult {
  py::dict summary;
  py::dict log;
};

struct CompareResult {
  py::list cells, paired, runs;
  std::string provenance;
};

// The log as plain data, taken from the runner (which holds no Python objects).
struct LogCopy {
  std::vector<std::string> columns, state_names;
  Eigen::MatrixXd values;  // rows × columns
};

py::object json_loads(const std::string& text) { return py::module_::import("json").attr("loads")(text); }

double degrees(double deg) { return deg * kDegToRad; }

struct RepeatResult {
  py::list repetitions;
  std::string table;
};

// run(..., repeat=N, learn=...): the series of `quatasc-bench run --repeat N [--learn]` at one pose.
RepeatResult run_series(const assembly::RunOptions& o, int repeat, bool learn,
                        const assembly::LearningSettings& settings) {
  if (repeat < 1) throw py::value_error("repeat: expected N >= 1 repetitions, got " + std::to_string(repeat));
  if (!o.faults.empty()) throw py::value_error("repeat: not with inject_faults");
  std::vector<assembly::PoseSeries> series(1);
  series[0].seed = o.seed;
  {
    py::gil_scoped_release release;
    series[0].repetitions = assembly::run_repetitions(o, repeat, learn, settings);
    if (!o.out_dir.empty())
      assembly::write_repetition_report(series, o.out_dir,
                                        std::string(learn ? "learning" : "baseline") + ": seed " +
                                            std::to_string(o.seed) + ", " + std::to_string(repeat) + " repetitions");
  }
  RepeatResult result;
  result.table = assembly::repetition_table(series);
  for (const assembly::RepetitionResult& r : series[0].repetitions) {
    py::dict d;
    d["repetition"] = r.repetition;
    d["summary"] = json_loads(assembly::to_json(r.summary));
    d["used_learning"] = r.used_learning;
    d["hole_offset_mm"] = py::make_tuple(r.hole_offset.x() * 1e3, r.hole_offset.y() * 1e3);
    d["true_hole_mm"] = py::make_tuple(r.true_hole.x() * 1e3, r.true_hole.y() * 1e3);
    d["hole_error_mm"] = r.hole_error * 1e3;
    d["start_height_mm"] = r.start_height * 1e3;
    d["max_feedforward"] = r.max_feedforward;
    py::dict speed, dwell;
    for (const auto& [state, factor] : r.speed_factors) speed[py::str(state)] = factor;
    for (const auto& [state, time] : r.dwells) dwell[py::str(state)] = time;
    d["speed_factors"] = speed;
    d["dwells_s"] = dwell;
    d["margin_violations"] = py::cast(r.margin_violations);
    result.repetitions.append(d);
  }
  return result;
}

py::object run(const std::optional<std::string>& task, const std::optional<std::string>& solver,
               const std::optional<std::string>& weighting, const std::optional<std::string>& representation,
               py::int_ seed, bool draw_uncertainty, py::handle case_offset, py::handle case_tilt,
               double uncertainty_scale, const std::optional<std::string>& out_dir, bool write_plots,
               std::optional<double> max_time, const std::vector<std::string>& inject_faults,
               const std::vector<std::string>& free_space_states, bool verbose, std::optional<int> repeat, bool learn,
               bool speedup, bool dwell) {
  if (learn && !repeat) throw py::value_error("learn: needs repeat=N (it learns from repetitions)");
  if (!learn && !speedup) throw py::value_error("speedup: only with learn=True");
  if (!learn && !dwell) throw py::value_error("dwell: only with learn=True");
  assembly::LearningSettings settings;
  settings.learn_speed = speedup;
  settings.learn_dwell = dwell;
  assembly::RunOptions o;
  o.task_file = task.value_or("");
  o.solver = solver.value_or("");
  o.weighting = weighting.value_or("");
  o.representation = representation.value_or("quaternion");
  if (seed < py::int_(0)) throw py::value_error("seed: expected a non-negative integer below 2^64");
  o.seed = seed.cast<std::uint64_t>();
  o.draw_uncertainty = draw_uncertainty;
  if (!(std::isfinite(uncertainty_scale) && uncertainty_scale >= 0))
    throw py::value_error("uncertainty_scale: expected a finite value >= 0");
  if (uncertainty_scale != 1.0 && !draw_uncertainty)
    throw py::value_error("uncertainty_scale: needs draw_uncertainty=True (it scales the drawn ranges)");
  o.uncertainty_scale = uncertainty_scale;
  // As `quatasc-bench run` takes them: [dx_mm, dy_mm, dyaw_deg] and [roll_deg, pitch_deg].
  py::array_t<double> keep;
  if (!case_offset.is_none()) {
    const auto v = vector_arg(case_offset, "case_offset", 3, keep);
    o.case_offset = Eigen::Vector3d(v[0] * 1e-3, v[1] * 1e-3, degrees(v[2]));
  }
  if (!case_tilt.is_none()) {
    const auto v = vector_arg(case_tilt, "case_tilt", 2, keep);
    o.case_tilt = Eigen::Vector2d(degrees(v[0]), degrees(v[1]));
    if (!(std::abs((*o.case_tilt)[0]) <= degrees(10) && std::abs((*o.case_tilt)[1]) <= degrees(10)))
      throw py::value_error("case_tilt: each angle must lie within +-10 deg");
  }
  if (o.case_offset && !o.case_offset->allFinite()) throw py::value_error("case_offset: expected finite values");
  o.out_dir = out_dir.value_or("");
  o.write_plots = write_plots;
  o.verbose = verbose;
  if (max_time) o.max_time = *max_time;
  for (const auto& f : inject_faults) o.faults.push_back(assembly::parse_fault_spec(f));  // as --inject-fault
  o.sensor_monitor.free_space_states = free_space_states;
  if (repeat) return py::cast(run_series(o, *repeat, learn, settings));
  LogCopy log;
  o.on_log = [&log](const assembly::RunLog& l, const std::vector<std::string>& states) {
    log.columns = l.columns();
    log.state_names = states;
    log.values.resize(l.rows(), static_cast<Eigen::Index>(log.columns.size()));
    for (int r = 0; r < l.rows(); ++r)
      for (Eigen::Index c = 0; c < log.values.cols(); ++c) log.values(r, c) = l.at(r, static_cast<int>(c));
  };
  assembly::RunSummary summary;
  {
    py::gil_scoped_release release;
    summary = assembly::run_assembly(o);
  }
  RunResult result;
  result.summary = json_loads(assembly::to_json(summary));
  for (std::size_t c = 0; c < log.columns.size(); ++c) {
    const auto column = log.values.col(static_cast<Eigen::Index>(c));
    if (log.columns[c] == "state") {  // log.csv writes the state's name
      py::list names;
      for (Eigen::Index r = 0; r < column.size(); ++r) {
        const auto k = static_cast<std::size_t>(column[r]);
        names.append(k < log.state_names.size() ? log.state_names[k] : std::string("?"));
      }
      result.log[log.columns[c].c_str()] = py::module_::import("numpy").attr("array")(names, "str");
    } else {
      result.log[log.columns[c].c_str()] = copy_vector(column);
    }
  }
  return py::cast(std::move(result));
}

// The Python name of a Sweep / RunPolicy field (compare's keyword: weightings).
[[noreturn]] void rethrow_as_keyword(const study::FieldError& e) {
  throw py::value_error((e.field() == "resolutions" ? std::string("weightings") : e.field()) + ": " + e.detail());
}

// A thin wrapper over quatasc.study: the same sweep and report as `quatasc-bench compare`,
// run in threads of this process.
CompareResult compare(const std::optional<std::string>& task, const std::optional<std::vector<std::string>>& solvers_,
                      const std::optional<std::vector<std::string>>& weightings,
                      const std::optional<std::vector<std::string>>& representations, int seeds, py::int_ first_seed,
                      double uncertainty_scale, std::optional<int> jobs, const std::string& shard,
                      const std::optional<std::string>& out_dir, bool progress) {
  study::Sweep s = study::Sweep::standard();
  if (task) s.task_file = *task;
  if (solvers_) s.solvers = *solvers_;
  if (weightings) s.resolutions = *weightings;
  if (representations) s.representations = *representations;
  s.seeds = seeds;
  if (first_seed < py::int_(0)) throw py::value_error("first_seed: expected a non-negative integer below 2^64");
  s.first_seed = first_seed.cast<std::uint64_t>();
  s.uncertainty_scale = uncertainty_scale;
  study::RunPolicy policy;
  policy.jobs = jobs.value_or(0);
  const auto slash = shard.find('/');
  try {
    if (slash == std::string::npos) throw std::invalid_argument(shard);
    std::size_t used_i = 0, used_n = 0;
    policy.shard_index = std::stoi(shard.substr(0, slash), &used_i);
    policy.shard_count = std::stoi(shard.substr(slash + 1), &used_n);
    if (used_i != slash || used_n != shard.size() - slash - 1) throw std::invalid_argument(shard);
  } catch (const std::exception&) {
    throw py::value_error("shard: expected 'I/N', got '" + shard + "'");
  }
  policy.progress = progress;
  if (out_dir) policy.trace_dir = (fs::path(*out_dir) / "traces").string();
  try {
    s.validate();
    policy.validate();
  } catch (const study::FieldError& e) {
    rethrow_as_keyword(e);
  }
  const study::Results results = run_study(s, policy);
  if (out_dir) {
    py::gil_scoped_release release;
    study::write_report(results, *out_dir);
  }
  const StudyRecords records = study_records(results);
  CompareResult result;
  result.cells = records.cells;
  result.paired = records.paired;
  result.runs = records.runs;
  result.provenance = results.provenance;
  return result;
}

}  // namespace

void bind_assembly(py::module_& m) {
  py::class_<RunResult>(m, "RunResult", "One assembly run: summary (summary.json) and log (log.csv's columns).")
      .def_readonly("summary", &RunResult::summary, "dict with the fields of summary.json")
      .def_readonly("log", &RunResult::log, "dict: log.csv's column name -> array (state: names)")
      .def("__repr__", [](const RunResult& r) {
        return "<quatasc.assembly.RunResult " + py::str(r.summary["reason"]).cast<std::string>() + ">";
      });
  py::class_<RepeatResult>(m, "RepeatResult",
                           "run(..., repeat=N): one dict per repetition and the per-repetition Markdown table.")
      .def_readonly("repetitions", &RepeatResult::repetitions,
                    "dicts: repetition, summary (summary.json), used_learning, hole_offset_mm, true_hole_mm, "
                    "hole_error_mm, start_height_mm, max_feedforward, speed_factors (state: factor), dwells_s "
                    "(state: learned dwell, NaN: the task's own), margin_violations (speed states that left "
                    "the force margin)")
      .def_readonly("table", &RepeatResult::table);
  py::class_<CompareResult>(m, "CompareResult", "A sweep: compare.json's cells, paired comparisons and runs.")
      .def_readonly("cells", &CompareResult::cells, "one dict per solver x weighting x representation")
      .def_readonly("paired", &CompareResult::paired, "one dict per paired comparison and measure")
      .def_readonly("runs", &CompareResult::runs, "one dict per run (compare.csv's row)")
      .def_readonly("provenance", &CompareResult::provenance);

  m.def("run", &run, py::arg("task") = py::none(), py::arg("solver") = py::none(), py::arg("weighting") = py::none(),
        py::arg("representation") = py::none(), py::arg("seed") = 0, py::arg("draw_uncertainty") = false,
        py::arg("case_offset") = py::none(), py::arg("case_tilt") = py::none(), py::kw_only(),
        py::arg("uncertainty_scale") = 1.0, py::arg("out_dir") = py::none(), py::arg("write_plots") = true,
        py::arg("max_time") = py::none(), py::arg("inject_faults") = std::vector<std::string>{},
        py::arg("free_space_states") = std::vector<std::string>{}, py::arg("verbose") = false,
        py::arg("repeat") = py::none(), py::arg("learn") = false, py::arg("speedup") = true, py::arg("dwell") = true,
        "Runs one assembly as `quatasc-bench run` does (None: the task file's choice; task None: the default "
        "task). case_offset [dx_mm, dy_mm, dyaw_deg], case_tilt [roll_deg, pitch_deg]: the truth, unknown to the "
        "controller. out_dir: also write log.csv, summary.json, replay.html (and the figures) there. inject_faults: "
        "['stale@3,samples=10', ...] as --inject-fault; free_space_states as --free-space-state; max_time [s] ends "
        "the run early. repeat=N: N repetitions at the pose (a RepeatResult, as `run --repeat N`); learn=True: each "
        "uses what the successful ones before it learned (docs/learning.md); speedup=False, dwell=False: without "
        "the speed adaptation or the learned dwell (as --no-speedup, --no-dwell). Releases the GIL.");
  m.def("compare", &compare, py::arg("task") = py::none(), py::arg("solvers") = py::none(),
        py::arg("weightings") = py::none(), py::arg("representations") = py::none(), py::arg("seeds") = 2,
        py::arg("first_seed") = 1, py::arg("uncertainty_scale") = 1.0, py::arg("jobs") = py::none(),
        py::arg("shard") = "0/1", py::arg("out_dir") = py::none(), py::arg("progress") = false,
        "The sweep of `quatasc-bench compare` (same options; quatasc.study in threads of this process, jobs at a "
        "time; jobs None: one per core). "
        "out_dir: also write compare.csv, compare.md, compare.json and the plots there. Releases the GIL.");
  m.def("default_task_file", &assembly::default_task_file,
        "tasks/estop_insertion.yaml of the data folder (installed share/quatasc, else the source tree's data/).");
}

}  // namespace quatasc::python
