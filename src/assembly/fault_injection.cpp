#include <quatasc/assembly/fault_injection.hpp>

#include <cmath>
#include <csignal>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace quatasc::assembly {

namespace {

constexpr FaultKind kAllKinds[] = {FaultKind::kNanWrench,
                                   FaultKind::kInfWrench,
                                   FaultKind::kStale,
                                   FaultKind::kSpike,
                                   FaultKind::kBiasDrift,
                                   FaultKind::kSolverInfeasible,
                                   FaultKind::kSolverIterationLimit,
                                   FaultKind::kSolverNumericalError,
                                   FaultKind::kSegfault};

std::string kind_list() {
  std::string s = "[";
  for (const FaultKind k : kAllKinds) s += std::string(s.size() > 1 ? ", " : "") + to_string(k);
  return s + "]";
}

qp::Status status_of(FaultKind kind) {
  switch (kind) {
    case FaultKind::kSolverInfeasible: return qp::Status::kInfeasible;
    case FaultKind::kSolverIterationLimit: return qp::Status::kIterationLimit;
    case FaultKind::kSolverNumericalError: return qp::Status::kNumericalError;
    default: return qp::Status::kSolved;
  }
}

// The decorator: forwards to the backend except on the samples the injector marks faulty.
class FaultySolver final : public qp::Solver {
 public:
  FaultySolver(std::unique_ptr<qp::Solver> inner, FaultInjector* injector)
      : inner_(std::move(inner)), injector_(injector) {}
  const char* name() const override { return inner_->name(); }
  qp::Capabilities capabilities() const override { return inner_->capabilities(); }
  void setup(const qp::Dimensions& dims) override { inner_->setup(dims); }
  bool setup_capacity(const qp::Dimensions& capacity) override { return inner_->setup_capacity(capacity); }
  qp::Status solve(const qp::Problem& problem, const qp::Solution* warm_start,
                   qp::Solution& solution) noexcept override {
    const qp::Status forced = injector_->forced_status();
    if (forced == qp::Status::kSolved) return inner_->solve(problem, warm_start, solution);
    injector_->forced_a_solve();
    // The qp::Solver contract on failure: x finite, zero. The active sets stay as they
    // were, a valid warm start for the next sample.
    solution.x.setZero();
    solution.info.status = forced;
    solution.info.iterations = 0;
    solution.info.primal_residual = solution.info.dual_residual = std::numeric_limits<double>::infinity();
    return forced;
  }

 private:
  std::unique_ptr<qp::Solver> inner_;
  FaultInjector* injector_;
};

double parse_number(const std::string& text, const std::string& field, const std::string& value) {
  std::size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(value, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != value.size() || !std::isfinite(v))
    throw std::invalid_argument("--inject-fault '" + text + "': " + field + " '" + value + "' is not a finite number");
  return v;
}

int parse_count(const std::string& text, const std::string& field, const std::string& value) {
  const double v = parse_number(text, field, value);
  if (v < 0 || v != std::floor(v) || v > 1e9)
    throw std::invalid_argument("--inject-fault '" + text + "': " + field + " '" + value +
                                "' is not a non-negative integer");
  return static_cast<int>(v);
}

}  // namespace

const char* to_string(FaultKind kind) {
  switch (kind) {
    case FaultKind::kNanWrench: return "nan";
    case FaultKind::kInfWrench: return "inf";
    case FaultKind::kStale: return "stale";
    case FaultKind::kSpike: return "spike";
    case FaultKind::kBiasDrift: return "drift";
    case FaultKind::kSolverInfeasible: return "infeasible";
    case FaultKind::kSolverIterationLimit: return "iteration_limit";
    case FaultKind::kSolverNumericalError: return "numerical_error";
    case FaultKind::kSegfault: return "segfault";
  }
  return "?";
}

bool is_solver_fault(FaultKind kind) { return status_of(kind) != qp::Status::kSolved; }

FaultSpec parse_fault_spec(const std::string& text) {
  const std::size_t at = text.find('@');
  if (at == std::string::npos)
    throw std::invalid_argument("--inject-fault '" + text + "': expected KIND@T[,key=value...] with KIND one of " +
                                kind_list());
  const std::string kind = text.substr(0, at);
  FaultSpec f;
  bool found = false;
  for (const FaultKind k : kAllKinds)
    if (kind == to_string(k)) {
      f.kind = k;
      found = true;
    }
  if (!found)
    throw std::invalid_argument("--inject-fault '" + text + "': unknown kind '" + kind + "'; kinds are " + kind_list());
  if (f.kind == FaultKind::kSpike) f.magnitude = 500.0;
  if (f.kind == FaultKind::kBiasDrift) {
    f.magnitude = 1.0;
    f.samples = 0;
  }
  std::stringstream rest(text.substr(at + 1));
  std::string item;
  std::getline(rest, item, ',');
  f.start = parse_number(text, "time", item);
  if (f.start < 0) throw std::invalid_argument("--inject-fault '" + text + "': time must be ≥ 0");
  while (std::getline(rest, item, ',')) {
    const std::size_t eq = item.find('=');
    const std::string key = item.substr(0, eq);
    const std::string value = eq == std::string::npos ? std::string() : item.substr(eq + 1);
    if (key == "samples") {
      f.samples = parse_count(text, key, value);
    } else if (key == "every") {
      f.every = parse_count(text, key, value);
    } else if (key == "magnitude") {
      f.magnitude = parse_number(text, key, value);
    } else if (key == "axis") {
      f.axis = parse_count(text, key, value);
      if (f.axis > 5)
        throw std::invalid_argument("--inject-fault '" + text + "': axis must be 0-5 (force x, y, z, torque x, y, z)");
    } else {
      throw std::invalid_argument("--inject-fault '" + text + "': unknown key '" + key +
                                  "'; keys are [samples, every, magnitude, axis]");
    }
  }
  return f;
}

FaultInjector::FaultInjector(std::vector<FaultSpec> faults, double sample_period)
    : faults_(std::move(faults)), activity_(faults_.size()), h_(sample_period) {
  if (!(sample_period > 0.0) || !std::isfinite(sample_period))
    throw std::invalid_argument("fault injection: the sample period must be positive and finite");
  for (std::size_t i = 0; i < faults_.size(); ++i) {
    const FaultSpec& f = faults_[i];
    const std::string where = "fault injection: fault " + std::to_string(i) + " (" + to_string(f.kind) + "): ";
    if (!(f.start >= 0.0) || !std::isfinite(f.start))
      throw std::invalid_argument(where + "start must be finite and ≥ 0");
    if (f.samples < 0) throw std::invalid_argument(where + "samples must be ≥ 0");
    if (f.every < 0) throw std::invalid_argument(where + "every must be ≥ 0");
    if (f.every > 0 && (f.samples == 0 || f.samples > f.every))
      throw std::invalid_argument(where + "a repeated fault needs 1 ≤ samples ≤ every");
    if (f.axis < 0 || f.axis > 5) throw std::invalid_argument(where + "axis must be 0-5");
    if (!std::isfinite(f.magnitude)) throw std::invalid_argument(where + "magnitude must be finite");
    if (is_solver_fault(f.kind)) has_solver_faults_ = true;
  }
}

controller::SolverFactory FaultInjector::wrap(controller::SolverFactory factory) {
  if (!has_solver_faults_) return factory;
  return [this, inner = std::move(factory)]() -> std::unique_ptr<qp::Solver> {
    std::unique_ptr<qp::Solver> s = inner();
    if (!s) return s;
    return std::make_unique<FaultySolver>(std::move(s), this);
  };
}

bool FaultInjector::active(std::size_t i, int k, double t) noexcept {
  const FaultSpec& f = faults_[i];
  Activity& a = activity_[i];
  // Half a sample of tolerance: a start given as a multiple of h hits that sample.
  if (a.first_sample < 0) {
    if (!(t >= f.start - 0.5 * h_)) return false;
    a.first_sample = k;
  }
  const int since = k - a.first_sample;
  if (f.every > 0) return since % f.every < f.samples;
  return f.samples == 0 || since < f.samples;
}

void FaultInjector::tared(double t) noexcept { tare_time_ = t; }

const task::WrenchReading& FaultInjector::sensor(int k, double t, const task::WrenchReading& in) noexcept {
  out_ = in;
  forced_ = qp::Status::kSolved;
  forced_counted_ = false;
  bool corrupted = false;
  for (std::size_t i = 0; i < faults_.size(); ++i) {
    if (!active(i, k, t)) continue;
    const FaultSpec& f = faults_[i];
    switch (f.kind) {
      case FaultKind::kNanWrench:
        out_.wrench.setConstant(std::numeric_limits<double>::quiet_NaN());
        corrupted = true;
        break;
      case FaultKind::kInfWrench:
        out_.wrench[2] = std::numeric_limits<double>::infinity();
        corrupted = true;
        break;
      case FaultKind::kStale:
        if (have_last_) {
          out_ = last_out_;
          corrupted = true;
        }
        break;
      case FaultKind::kSpike:
        out_.wrench[f.axis] += f.magnitude;
        corrupted = true;
        break;
      case FaultKind::kBiasDrift: {
        const double t_start = f.start > tare_time_ ? f.start : tare_time_;
        if (t > t_start) out_.wrench[f.axis] += f.magnitude * (t - t_start);
        corrupted = true;
        break;
      }
      case FaultKind::kSolverInfeasible:
      case FaultKind::kSolverIterationLimit:
      case FaultKind::kSolverNumericalError:
        // The first solver fault listed wins when several are active at once.
        if (forced_ == qp::Status::kSolved) forced_ = status_of(f.kind);
        break;
      case FaultKind::kSegfault:
        // A crash of the process running the control loop, as a bug would crash it
        // (SIGSEGV): what a sweep's child-process policy must survive.
        std::raise(SIGSEGV);
        break;
    }
  }
  if (corrupted) ++corrupted_samples_;
  last_out_ = out_;
  have_last_ = true;
  return out_;
}

}  // namespace quatasc::assembly
