// quatasc.qp: the dense QP of qp/problem.hpp, .qp files (qp/qp_file.hpp) and the backends of
// the solver registry.
//
//   minimize ½ xᵀHx + gᵀx (+ r)  s.t.  A_eq x = b_eq,  l_c ≤ C x ≤ u_c,  l ≤ x ≤ u
//
// A Problem holds the C++ qp::Problem: its fields are numpy views of it (writable, no copy),
// and solve(problem) passes it to the backend as it is. solve(H, g, ...) copies the arrays
// into a new qp::Problem first.

#include "bindings.hpp"
#include "numpy_args.hpp"

#include <quatasc/qp/problem.hpp>
#include <quatasc/qp/qp_file.hpp>
#include <quatasc/qp/solver_settings.hpp>
#include <quatasc/solvers/registry/registry.hpp>

#include <pybind11/stl.h>

#include <chrono>
#include <limits>
#include <mutex>
#include <optional>
#include <stdexcept>

namespace quatasc::python {

namespace {

// A qp::Problem with what a .qp file adds: the constant r of the objective, the name and
// the reference optimum (NaN when not from a file).
struct PyProblem {
  qp::Problem problem;
  double r = 0.0;
  std::string name;
  double reference_objective = std::numeric_limits<double>::quiet_NaN();
};

struct PyResult {
  qp::Solution solution;
  std::optional<double> objective;  // None unless solved, as `quatasc-qp solve` prints null
  std::string solver;
  double solve_time_us = 0.0;
};

// Backends that do not declare qp::Capabilities::thread_safe (Ipopt: its MUMPS keeps
// process-wide state) solve one at a time; the others concurrently.
std::mutex& serial_mutex() {
  static std::mutex m;
  return m;
}

bool off_diagonal_zero(const Eigen::MatrixXd& H) {
  for (Eigen::Index j = 0; j < H.cols(); ++j)
    for (Eigen::Index i = 0; i < H.rows(); ++i)
      if (i != j && H(i, j) != 0.0) return false;
  return true;
}

// Builds a problem from the keyword arrays (copies them), every shape checked by name.
PyProblem problem_from_arrays(py::handle H, py::handle g, py::handle A_eq, py::handle b_eq, py::handle C,
                              py::handle l_c, py::handle u_c, py::handle l, py::handle u) {
  py::array_t<double> keep;
  const Eigen::MatrixXd H_ = matrix_arg(H, "H", -1, -1, keep);
  if (H_.rows() != H_.cols())
    throw py::value_error("H: expected shape (n, n), got (" + std::to_string(H_.rows()) + ", " +
                          std::to_string(H_.cols()) + ")");
  const Eigen::Index n = H_.rows();
  if (n < 1) throw py::value_error("H: expected shape (n, n) with n >= 1, got (0, 0)");
  if (g.is_none()) throw py::value_error("g: required, shape " + shape_text({n}));
  if (A_eq.is_none() != b_eq.is_none())
    throw py::value_error(A_eq.is_none() ? "A_eq: required with b_eq, shape (n_eq, " + std::to_string(n) + ")"
                                         : "b_eq: required with A_eq, shape (n_eq,)");
  if (C.is_none() && !(l_c.is_none() && u_c.is_none()))
    throw py::value_error("C: required with l_c / u_c, shape (n_ineq, " + std::to_string(n) + ")");
  Eigen::Index n_eq = 0, n_ineq = 0;
  Eigen::MatrixXd A_, C_;
  if (!A_eq.is_none()) {
    A_ = matrix_arg(A_eq, "A_eq", -1, n, keep);
    n_eq = A_.rows();
  }
  if (!C.is_none()) {
    C_ = matrix_arg(C, "C", -1, n, keep);
    n_ineq = C_.rows();
  }
  PyProblem p;
  p.problem.resize({static_cast<int>(n), static_cast<int>(n_eq), static_cast<int>(n_ineq)});
  qp::Problem& q = p.problem;
  q.H = H_;
  q.g = vector_arg(g, "g", n, keep);
  if (n_eq) {
    q.A_eq = A_;
    q.b_eq = vector_arg(b_eq, "b_eq", n_eq, keep);
  } else if (!b_eq.is_none()) {
    vector_arg(b_eq, "b_eq", 0, keep);  // A_eq with 0 rows: b_eq must be empty too
  }
  if (!C.is_none()) {
    q.C = C_;
    if (!l_c.is_none()) q.l_c = vector_arg(l_c, "l_c", n_ineq, keep);
    if (!u_c.is_none()) q.u_c = vector_arg(u_c, "u_c", n_ineq, keep);
  }
  if (!l.is_none()) q.l = vector_arg(l, "l", n, keep);
  if (!u.is_none()) q.u = vector_arg(u, "u", n, keep);
  q.hessian_is_diagonal = off_diagonal_zero(q.H);
  return p;
}

// {"max_iterations": 50, "warm_start": False} as named values (a bool is 1 or 0).
qp::SolverSettings settings_arg(py::handle settings) {
  qp::SolverSettings out;
  if (settings.is_none()) return out;
  if (!py::isinstance<py::dict>(settings)) throw py::value_error("settings: expected a dict of name: value");
  for (const auto& item : settings.cast<py::dict>()) {
    if (!py::isinstance<py::str>(item.first)) throw py::value_error("settings: names must be strings");
    const std::string name = item.first.cast<std::string>();
    if (!py::isinstance<py::bool_>(item.second) && !py::isinstance<py::int_>(item.second) &&
        !py::isinstance<py::float_>(item.second))
      throw py::value_error("settings: '" + name + "' must be a number or a bool");
    out.set(name, item.second.cast<double>());
  }
  return out;
}

PyResult solve_problem(const PyProblem& p, const std::string& solver_name, const qp::SolverSettings& settings) {
  auto solver = solvers::make(solver_name, settings);  // ValueError naming the solver, setting and value
  const qp::Dimensions d = p.problem.dimensions();
  const auto& q = p.problem;
  // The fields are views users may have reshaped only through the checked setters, but
  // check the sizes once more: a backend asserts, it does not throw.
  if (q.H.rows() != d.n || q.H.cols() != d.n || q.A_eq.rows() != d.n_eq || q.A_eq.cols() != d.n ||
      q.C.rows() != d.n_ineq || q.C.cols() != d.n || q.u_c.size() != d.n_ineq || q.l.size() != d.n || q.u.size() != d.n)
    throw py::value_error("problem: inconsistent sizes");
  PyResult result;
  result.solver = solver_name;
  py::gil_scoped_release release;
  std::unique_lock<std::mutex> lock(serial_mutex(), std::defer_lock);
  if (!solver->capabilities().thread_safe) lock.lock();
  solver->setup(d);
  result.solution.resize(d);
  const auto t0 = std::chrono::steady_clock::now();
  solver->solve(q, nullptr, result.solution);
  result.solve_time_us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
  if (result.solution.info.status == qp::Status::kSolved) result.objective = q.objective(result.solution.x) + p.r;
  return result;
}

// A writable field of the problem: the getter is a view, the setter copies with the shape kept.
template <typename Member>
void vector_field(py::class_<PyProblem>& c, const char* name, Member member, const char* doc) {
  c.def_property(
      name, [member](PyProblem& p) -> Eigen::VectorXd& { return p.problem.*member; },
      [member, name](PyProblem& p, py::handle value) {
        py::array_t<double> keep;
        Eigen::VectorXd& v = p.problem.*member;
        v = vector_arg(value, name, v.size(), keep);
      },
      py::return_value_policy::reference_internal, doc);
}

template <typename Member>
void matrix_field(py::class_<PyProblem>& c, const char* name, Member member, const char* doc) {
  c.def_property(
      name, [member](PyProblem& p) -> Eigen::MatrixXd& { return p.problem.*member; },
      [member, name](PyProblem& p, py::handle value) {
        py::array_t<double> keep;
        Eigen::MatrixXd& M = p.problem.*member;
        M = matrix_arg(value, name, M.rows(), M.cols(), keep);
        if (member == &qp::Problem::H) p.problem.hessian_is_diagonal = off_diagonal_zero(M);
      },
      py::return_value_policy::reference_internal, doc);
}

// qp.Problem: the arrays of a qp::Problem as numpy views.
void bind_problem(py::module_& m) {
  py::class_<PyProblem> problem(m, "Problem",
                                "min 1/2 x^T H x + g^T x (+ r) s.t. A_eq x = b_eq, l_c <= C x <= u_c, l <= x <= u. "
                                "The fields are numpy views of the C++ qp::Problem (writing into them changes the "
                                "problem; assigning copies and keeps the shape).");
  problem
      .def(py::init([](py::handle H, py::handle g, py::handle A_eq, py::handle b_eq, py::handle C, py::handle l_c,
                       py::handle u_c, py::handle l,
                       py::handle u) { return problem_from_arrays(H, g, A_eq, b_eq, C, l_c, u_c, l, u); }),
           py::arg("H"), py::arg("g"), py::arg("A_eq") = py::none(), py::arg("b_eq") = py::none(),
           py::arg("C") = py::none(), py::arg("l_c") = py::none(), py::arg("u_c") = py::none(),
           py::arg("l") = py::none(), py::arg("u") = py::none(),
           "Copies the arrays; missing rows are absent, missing bounds infinite.")
      .def_property_readonly(
          "dimensions",
          [](const PyProblem& p) {
            const auto d = p.problem.dimensions();
            return py::make_tuple(d.n, d.n_eq, d.n_ineq);
          },
          "(n, n_eq, n_ineq)")
      .def_readwrite("r", &PyProblem::r, "Constant term of the objective (0 unless read from a .qp file).")
      .def_readonly("name", &PyProblem::name, "The .qp file's name ('' otherwise).")
      .def_readonly("reference_objective", &PyProblem::reference_objective,
                    "The .qp file's reference optimum, r included (NaN otherwise).")
      .def_property(
          "hessian_is_diagonal", [](const PyProblem& p) { return p.problem.hessian_is_diagonal; },
          [](PyProblem& p, bool v) { p.problem.hessian_is_diagonal = v; },
          "Hint to the backends (set from H when it is given).")
      .def(
          "objective",
          [](const PyProblem& p, py::handle x) {
            py::array_t<double> keep;
            return p.problem.objective(vector_arg(x, "x", p.problem.dimensions().n, keep)) + p.r;
          },
          py::arg("x"), "1/2 x^T H x + g^T x + r.");
  matrix_field(problem, "H", &qp::Problem::H, "n x n, symmetric positive definite for active_set");
  vector_field(problem, "g", &qp::Problem::g, "n");
  matrix_field(problem, "A_eq", &qp::Problem::A_eq, "n_eq x n");
  vector_field(problem, "b_eq", &qp::Problem::b_eq, "n_eq");
  matrix_field(problem, "C", &qp::Problem::C, "n_ineq x n");
  vector_field(problem, "l_c", &qp::Problem::l_c, "n_ineq (-inf: unbounded below)");
  vector_field(problem, "u_c", &qp::Problem::u_c, "n_ineq (+inf: unbounded above)");
  vector_field(problem, "l", &qp::Problem::l, "n (-inf: free)");
  vector_field(problem, "u", &qp::Problem::u, "n (+inf: free)");
}

// qp.Result: one solve's status, solution, multipliers and residuals.
void bind_result(py::module_& m) {
  py::class_<PyResult>(m, "Result",
                       "One solve. Multipliers (one convention for every backend): H x + g + A_eq^T y_eq + C^T z_c "
                       "+ z_b = 0, z > 0 only at an upper bound, z < 0 only at a lower one.")
      .def_property_readonly(
          "status", [](const PyResult& r) { return qp::to_string(r.solution.info.status); },
          "'solved', 'infeasible', 'iteration_limit', 'numerical_error', 'unsupported' or "
          "'invalid_input' (as quatasc-qp solve prints)")
      .def_property_readonly(
          "x", [](PyResult& r) -> Eigen::VectorXd& { return r.solution.x; },
          py::return_value_policy::reference_internal, "n; finite (zero unless solved)")
      .def_readonly("objective", &PyResult::objective,
                    "1/2 x^T H x + g^T x + r when solved, else None (quatasc-qp prints null)")
      .def_property_readonly("iterations", [](const PyResult& r) { return r.solution.info.iterations; })
      .def_property_readonly(
          "y_eq", [](PyResult& r) -> Eigen::VectorXd& { return r.solution.y_eq; },
          py::return_value_policy::reference_internal, "n_eq multipliers of A_eq x = b_eq")
      .def_property_readonly(
          "z_c", [](PyResult& r) -> Eigen::VectorXd& { return r.solution.z_c; },
          py::return_value_policy::reference_internal, "n_ineq multipliers of the C rows")
      .def_property_readonly(
          "z_b", [](PyResult& r) -> Eigen::VectorXd& { return r.solution.z_b; },
          py::return_value_policy::reference_internal, "n multipliers of the bounds")
      .def_property_readonly(
          "multipliers",
          [](py::object self) {
            py::dict d;
            for (const char* k : {"y_eq", "z_c", "z_b"}) d[k] = self.attr(k);
            return d;
          },
          "{'y_eq': ..., 'z_c': ..., 'z_b': ...}")
      .def_property_readonly("primal_residual", [](const PyResult& r) { return r.solution.info.primal_residual; })
      .def_property_readonly("dual_residual", [](const PyResult& r) { return r.solution.info.dual_residual; })
      .def_readonly("solver", &PyResult::solver)
      .def_readonly("solve_time_us", &PyResult::solve_time_us, "Wall time of the backend's solve() [us]")
      .def("__repr__", [](const PyResult& r) {
        return "<quatasc.qp.Result " + std::string(qp::to_string(r.solution.info.status)) + ", " +
               std::to_string(r.solution.info.iterations) + " iterations>";
      });
}

// solve(), read_qp_file(), backend_names(), capabilities().
void bind_qp_functions(py::module_& m) {
  m.def(
      "solve",
      [](py::handle H, py::handle g, py::handle A_eq, py::handle b_eq, py::handle C, py::handle l_c, py::handle u_c,
         py::handle l, py::handle u, const std::string& solver, py::handle settings) {
        const qp::SolverSettings solver_settings = settings_arg(settings);
        if (py::isinstance<PyProblem>(H)) {
          for (py::handle other : {g, A_eq, b_eq, C, l_c, u_c, l, u})
            if (!other.is_none())
              throw py::value_error("solve: give either a Problem or the arrays H, g, ..., not both");
          return solve_problem(H.cast<const PyProblem&>(), solver, solver_settings);
        }
        return solve_problem(problem_from_arrays(H, g, A_eq, b_eq, C, l_c, u_c, l, u), solver, solver_settings);
      },
      py::arg("H"), py::arg("g") = py::none(), py::arg("A_eq") = py::none(), py::arg("b_eq") = py::none(),
      py::arg("C") = py::none(), py::arg("l_c") = py::none(), py::arg("u_c") = py::none(), py::arg("l") = py::none(),
      py::arg("u") = py::none(), py::arg("solver") = "active_set", py::arg("settings") = py::none(),
      "Solves a QP given as arrays (copied into a qp::Problem) or as a Problem (not copied) with one backend "
      "(backend_names()) and its settings (a dict, e.g. {'max_iterations': 50}; validated, ValueError "
      "naming the setting); releases the GIL while solving.");
  m.def(
      "read_qp_file",
      [](const std::string& path) {
        const qp::QpFile file = qp::read_qp_file(path);
        // A hierarchy read as one QP would silently drop its priorities.
        if (file.has_priority)
          throw std::runtime_error(path +
                                   ":0: priority: a hierarchy (priority section); the Python module reads "
                                   "single-level .qp files only (solve it with quatasc-qp solve)");
        PyProblem p;
        p.problem = qp::to_problem(file);
        p.r = file.r;
        p.name = file.name;
        p.reference_objective = file.objective;
        return p;
      },
      py::arg("path"), py::call_guard<py::gil_scoped_release>(),
      "Reads a .qp file (Maros-Meszaros format) into a Problem; ValueError 'path:line: field: what' if malformed "
      "or a hierarchy (a priority section: not bound in Python).");
  m.def("backend_names", &solvers::backend_names,
        "The backend names of the registry, in its order (e.g. ['pinv', 'active_set', 'ipopt']).");
  m.def(
      "capabilities",
      [](const std::string& name) {
        const qp::Capabilities c = solvers::make(name)->capabilities();  // ValueError for an unknown name
        py::dict hierarchy;
        hierarchy["proximal_weight"] = c.hierarchy.proximal_weight;
        hierarchy["faces_as_equalities"] = c.hierarchy.faces_as_equalities;
        py::dict d;
        d["inequalities"] = c.inequalities;
        d["warm_start"] = c.warm_start;
        d["real_time_safe"] = c.real_time_safe;
        d["thread_safe"] = c.thread_safe;
        d["needs_positive_definite_hessian"] = c.needs_positive_definite_hessian;
        d["accuracy"] = c.accuracy;
        d["hierarchy"] = hierarchy;
        return d;
      },
      py::arg("solver"),
      "What a backend declares (qp::Capabilities): inequalities, warm_start, real_time_safe, thread_safe, "
      "needs_positive_definite_hessian, accuracy (the KKT residual of its solved answers) and hierarchy "
      "{proximal_weight, faces_as_equalities}.");
}

}  // namespace

void bind_qp(py::module_& m) {
  bind_problem(m);
  bind_result(m);
  bind_qp_functions(m);
}

}  // namespace quatasc::python
