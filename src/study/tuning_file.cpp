// load_tuning_file(): the YAML tuning file → TuningFile, with every check a tune needs made
// before the first run (tuning_file.hpp lists them).

#include <quatasc/study/tuning_file.hpp>

#include <quatasc/assembly/task_file.hpp>
#include <quatasc/study/sweep.hpp>
#include <quatasc/study/task_values.hpp>

#include "yaml/key_path_style.hpp"
#include "yaml/map_reader.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace quatasc::study {
namespace {

namespace fs = std::filesystem;
using yaml_values::KeyPathStyle;
using Map = yaml_values::MapReader<KeyPathStyle>;

constexpr std::size_t kMaxTuningFileBytes = 1u << 20;

std::string read_file(const std::string& path, const std::string& what, std::size_t limit) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw std::runtime_error(path + ": is a folder, not a " + what);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open the " + what);
  std::string text(limit + 1, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<std::size_t>(in.gcount()));
  if (text.size() > limit)
    throw std::runtime_error(path + ": the " + what + " is larger than " + std::to_string(limit) + " bytes");
  return text;
}

std::string child(const std::string& where, const std::string& key) { return where.empty() ? key : where + "." + key; }

class Reader {
 public:
  Reader(std::string source, std::string base) : style_{source}, source_(std::move(source)), base_(std::move(base)) {}

  TuningFile read(const std::string& text) {
    YAML::Node root;
    try {
      root = YAML::Load(text);
    } catch (const YAML::Exception& e) {
      std::ostringstream os;
      os << source_ << ":" << e.mark.line + 1 << ": not valid YAML: " << e.msg;
      throw std::runtime_error(os.str());
    }
    if (!root.IsMap()) throw std::runtime_error(source_ + ": a tuning file is a map (version, task, parameters, ...)");
    static const std::vector<std::string> keys{"version",     "task",  "runs",      "parameters", "objective",
                                               "constraints", "seeds", "optimizer", "description"};
    Map top(style_, root, "", &keys);
    TuningFile f;
    f.path = source_;
    f.text = text;
    const YAML::Node& version = top.require("version", "1");
    if (yaml_values::read_integer<int>(top.style(), version, "version", "1") != 1)
      top.fail(&version, "version", "only version 1 exists");
    read_task(top, f);
    RunSetNodes run_sets;  // for the seeds' check of each set's own tuning seeds
    if (const YAML::Node* runs = top.find("runs")) run_sets = read_runs(*runs, f);
    read_parameters(top.require("parameters", "a list of {key, min, max[, scale]}"), f);
    if (const YAML::Node* o = top.find("objective")) read_objective(*o, f.objective);
    if (const YAML::Node* c = top.find("constraints")) read_constraints(*c, f.constraints);
    read_seeds(top.require("seeds", "{tuning: {first, count}, confirmation: {first, count}}"), run_sets, f);
    if (const YAML::Node* o = top.find("optimizer")) read_optimizer(*o, f);
    top.find("description");
    return f;
  }

 private:
  double number(const Map& m, const char* key, const std::string& expected) const {
    return yaml_values::read_number(style_, m.require(key, expected), child(m.context(), key), expected);
  }
  double number_or(const Map& m, const char* key, double fallback, const std::string& expected) const {
    const YAML::Node* n = m.find(key);
    return n ? yaml_values::read_number(style_, *n, child(m.context(), key), expected) : fallback;
  }
  bool boolean_or(const Map& m, const char* key, bool fallback) const {
    const YAML::Node* n = m.find(key);
    return n ? yaml_values::read_boolean(style_, *n, child(m.context(), key)) : fallback;
  }
  std::string text_or(const Map& m, const char* key, const std::string& fallback) const {
    const YAML::Node* n = m.find(key);
    if (!n) return fallback;
    if (!n->IsScalar() || n->Scalar().empty()) m.fail(n, key, "expected a name, got " + yaml_values::describe(*n));
    return n->Scalar();
  }
  [[noreturn]] void fail_at(const Map& m, const YAML::Node& at, const std::string& key, const std::string& why) const {
    m.fail(&at, key, why);
  }

  void read_task(const Map& top, TuningFile& f) const {
    const YAML::Node& task = top.require("task", "the task file to tune, relative to this file");
    if (!task.IsScalar() || task.Scalar().empty())
      top.fail(&task, "task", "expected a file name, got " + yaml_values::describe(task));
    fs::path p(task.Scalar());
    if (p.is_relative()) p = fs::path(base_) / p;
    f.task_file = p.lexically_normal().string();
    try {
      f.task_text = read_file(f.task_file, "task file", assembly::kMaxTaskFileBytes);
      // The task as it is must load: a tune of a broken task would fail in every run.
      assembly::parse_task_as_file(f.task_text, f.task_file);
    } catch (const std::exception& e) {
      top.fail(&task, "task", std::string("the task file does not load: ") + e.what());
    }
  }

  /// Each set of runs' node and its name in messages, for checks that need the seeds section.
  using RunSetNodes = std::vector<std::pair<YAML::Node, std::string>>;

  RunSetNodes read_runs(const YAML::Node& node, TuningFile& f) const {
    f.runs.clear();
    RunSetNodes sets;
    if (node.IsSequence()) {
      if (node.size() == 0)
        throw std::runtime_error(source_ + ":" + std::to_string(yaml_values::line_of(node)) +
                                 ": key 'runs': expected a map {solver, weighting, representation, "
                                 "uncertainty_scale} or a non-empty list of them");
      for (std::size_t i = 0; i < node.size(); ++i) {
        f.runs.push_back(read_run_set(node[i], "runs." + std::to_string(i)));
        sets.push_back({node[i], "runs." + std::to_string(i)});
      }
    } else {
      f.runs.push_back(read_run_set(node, "runs"));
      sets.push_back({node, "runs"});
    }
    return sets;
  }

  TuningRuns read_run_set(const YAML::Node& node, const std::string& where) const {
    static const std::vector<std::string> keys{"solver", "weighting", "representation", "uncertainty_scale",
                                               "tuning_seeds"};
    Map m(style_, node, where, &keys);
    TuningRuns r;
    r.solver = text_or(m, "solver", r.solver);
    r.weighting = text_or(m, "weighting", r.weighting);
    r.representation = text_or(m, "representation", r.representation);
    r.uncertainty_scale = number_or(m, "uncertainty_scale", r.uncertainty_scale, "a scale >= 0");
    if (!(r.uncertainty_scale >= 0.0))
      m.fail(m.find("uncertainty_scale"), "uncertainty_scale", "must be >= 0 (0: the nominal scene)");
    if (const YAML::Node* seeds = m.find("tuning_seeds")) r.tuning_seeds = seed_range(*seeds, where + ".tuning_seeds");
    // The names as a study checks them, here so that a typo stops the tune before its first
    // run and names its line.
    Sweep check;
    check.task_file = "-";
    check.solvers = {r.solver};
    check.resolutions = {r.weighting};
    check.representations = {r.representation};
    try {
      check.validate();
    } catch (const FieldError& e) {
      const char* key = e.field() == "solvers"           ? "solver"
                        : e.field() == "representations" ? "representation"
                                                         : "weighting";
      const YAML::Node* at = m.find(key);
      m.fail(at ? at : &node, key, e.detail());
    }
    return r;
  }

  void read_parameters(const YAML::Node& list, TuningFile& f) const {
    if (!list.IsSequence() || list.size() == 0)
      throw std::runtime_error(source_ + ":" + std::to_string(yaml_values::line_of(list)) +
                               ": key 'parameters': expected a non-empty list of {key, min, max[, scale]}, got " +
                               yaml_values::describe(list));
    static const std::vector<std::string> keys{"key", "keys", "min", "max", "scale", "start"};
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string where = "parameters." + std::to_string(i);
      Map m(style_, list[i], where, &keys);
      // `key: path`, or `keys: [path, ...]` for tied numbers that take one value.
      const YAML::Node* one = m.find("key");
      const YAML::Node* many = m.find("keys");
      if ((one != nullptr) == (many != nullptr))
        m.fail(one ? one : many, one ? "key" : "keys",
               "give either key (one key path) or keys (a list of key paths that take one value)");
      // Each key path with its node (held by value: yaml-cpp's iterators give temporaries).
      std::vector<std::pair<std::string, YAML::Node>> paths;
      const char* field = one ? "key" : "keys";
      if (one) {
        paths.emplace_back(one->IsScalar() ? one->Scalar() : std::string(), *one);
      } else {
        if (!many->IsSequence() || many->size() == 0)
          m.fail(many, "keys", "expected a non-empty list of key paths, got " + yaml_values::describe(*many));
        for (const YAML::Node& at : *many) paths.emplace_back(at.IsScalar() ? at.Scalar() : std::string(), at);
      }
      TunedParameter p;
      for (const auto& [path, node] : paths) {
        if (path.empty()) fail_at(m, node, field, "expected a key path, got " + yaml_values::describe(node));
        for (const TunedParameter& q : f.parameters) {
          bool taken = q.key_path == path;
          for (const std::string& t : q.tied) taken = taken || t == path;
          if (taken) fail_at(m, node, field, "'" + path + "' is tuned twice");
        }
        if (path == p.key_path || std::find(p.tied.begin(), p.tied.end(), path) != p.tied.end())
          fail_at(m, node, field, "'" + path + "' is tuned twice");
        if (p.key_path.empty())
          p.key_path = path;
        else
          p.tied.push_back(path);
      }
      p.min = number(m, "min", "the range's lower end");
      p.max = number(m, "max", "the range's upper end");
      const std::string scale = text_or(m, "scale", "linear");
      if (scale == "log")
        p.scale = ParameterScale::kLog;
      else if (scale != "linear")
        m.fail(m.find("scale"), "scale", "unknown scale '" + scale + "'; scales are [linear, log]");
      if (!(p.min < p.max)) m.fail(m.find("max"), "max", "the range needs min < max");
      if (p.scale == ParameterScale::kLog && !(p.min > 0.0))
        m.fail(m.find("min"), "min", "a log scale needs min > 0 (for a negative quantity tune it on a linear scale)");
      TaskValue v;
      for (std::size_t k = 0; k < paths.size(); ++k) {
        TaskValue here;
        try {
          here = find_task_value(f.task_text, paths[k].first);
        } catch (const std::invalid_argument& e) {
          fail_at(m, paths[k].second, field,
                  std::string("not a number of the task file ") + f.task_file + ": " + e.what());
        }
        if (k == 0)
          v = here;
        else if (here.value != v.value)
          fail_at(m, paths[k].second, field,
                  "'" + paths[k].first + "' starts at " + shortest_decimal(here.value) + " where '" + p.key_path +
                      "' starts at " + shortest_decimal(v.value) + ": tied numbers must start equal");
      }
      // The tune starts from the task's own value, or from `start` (a point a study found,
      // say); the report and the tuned file's header still give the task's value as "before".
      const YAML::Node* start_node = m.find("start");
      const double start = start_node ? number(m, "start", "the value the tune starts from") : v.value;
      if (start_node && !(start >= p.min && start <= p.max))
        m.fail(
            start_node, "start",
            shortest_decimal(start) + " is outside [" + shortest_decimal(p.min) + ", " + shortest_decimal(p.max) + "]");
      if (!start_node && !(v.value >= p.min && v.value <= p.max))
        m.fail(m.find("min"), "min",
               "the task's own value " + shortest_decimal(v.value) + " (" + f.task_file + ":" + std::to_string(v.line) +
                   ") is outside [" + shortest_decimal(p.min) + ", " + shortest_decimal(p.max) +
                   "]: the tune starts from it (or give start)");
      // Both ends of the range must be values the task file accepts.
      for (const char* end : {"min", "max"}) {
        const double value = std::string(end) == "min" ? p.min : p.max;
        try {
          std::vector<std::pair<std::string, double>> ends{{p.key_path, value}};
          for (const std::string& t : p.tied) ends.emplace_back(t, value);
          assembly::parse_task_as_file(replace_task_values(f.task_text, ends), f.task_file);
        } catch (const std::exception& e) {
          m.fail(m.find(end), end,
                 "the task file refuses " + shortest_decimal(value) + " for '" + p.key_path + "': " + e.what());
        }
      }
      f.parameters.push_back(p);
      f.start.push_back(start);
      f.task_values.push_back(v.value);
      f.parameter_lines.push_back(yaml_values::line_of(list[i]));
    }
  }

  void read_objective(const YAML::Node& node, TuningObjective& o) const {
    static const std::vector<std::string> keys{"sigma_weight", "failure_penalty_s"};
    Map m(style_, node, "objective", &keys);
    o.sigma_weight = number_or(m, "sigma_weight", o.sigma_weight, "a weight >= 0");
    if (!(o.sigma_weight >= 0.0)) m.fail(m.find("sigma_weight"), "sigma_weight", "must be >= 0");
    o.failure_penalty_s = number_or(m, "failure_penalty_s", o.failure_penalty_s, "a time [s] >= 0");
    if (!(o.failure_penalty_s >= 0.0)) m.fail(m.find("failure_penalty_s"), "failure_penalty_s", "must be >= 0");
  }

  void read_constraints(const YAML::Node& node, TuningConstraints& c) const {
    static const std::vector<std::string> keys{"min_success_rate", "wilson_lower_bound", "max_peak_force_N",
                                               "no_qp_failure", "joint_limits_respected"};
    Map m(style_, node, "constraints", &keys);
    c.min_success_rate = number_or(m, "min_success_rate", c.min_success_rate, "a rate in [0, 1]");
    if (!(c.min_success_rate >= 0.0 && c.min_success_rate <= 1.0))
      m.fail(m.find("min_success_rate"), "min_success_rate", "must be in [0, 1]");
    c.wilson_lower_bound = boolean_or(m, "wilson_lower_bound", c.wilson_lower_bound);
    c.max_peak_force_N = number_or(m, "max_peak_force_N", c.max_peak_force_N, "a force [N] > 0");
    if (!(c.max_peak_force_N > 0.0)) m.fail(m.find("max_peak_force_N"), "max_peak_force_N", "must be > 0");
    c.no_qp_failure = boolean_or(m, "no_qp_failure", c.no_qp_failure);
    c.joint_limits_respected = boolean_or(m, "joint_limits_respected", c.joint_limits_respected);
  }

  SeedRange seed_range(const YAML::Node& node, const std::string& where) const {
    static const std::vector<std::string> keys{"first", "count"};
    Map m(style_, node, where, &keys);
    SeedRange r;
    r.first = yaml_values::read_integer<std::uint64_t>(style_, m.require("first", "the first seed"),
                                                       child(where, "first"), "a seed >= 0");
    r.count = yaml_values::read_integer<int>(style_, m.require("count", "how many seeds"), child(where, "count"),
                                             "a count >= 1");
    if (r.count < 1) m.fail(m.find("count"), "count", "must be >= 1");
    if (r.first > UINT64_MAX - static_cast<std::uint64_t>(r.count))
      m.fail(m.find("first"), "first", "the range runs past the largest seed");
    return r;
  }

  void read_seeds(const YAML::Node& node, const RunSetNodes& run_sets, TuningFile& f) const {
    static const std::vector<std::string> keys{"tuning", "confirmation"};
    Map m(style_, node, "seeds", &keys);
    f.tuning_seeds = seed_range(m.require("tuning", "{first, count}"), "seeds.tuning");
    f.confirmation_seeds = seed_range(m.require("confirmation", "{first, count}"), "seeds.confirmation");
    if (f.tuning_seeds.overlaps(f.confirmation_seeds))
      m.fail(m.find("confirmation"), "confirmation",
             "seeds " + range_text(f.confirmation_seeds) + " overlap the tuning seeds " + range_text(f.tuning_seeds) +
                 ": the confirmation must use draws the tune never saw");
    // A set's own tuning seeds (read before the confirmation's range was known).
    for (std::size_t i = 0; i < f.runs.size() && i < run_sets.size(); ++i) {
      const SeedRange& own = f.runs[i].tuning_seeds;
      if (!own.overlaps(f.confirmation_seeds)) continue;
      const auto& [set_node, where] = run_sets[i];
      Map set(style_, set_node, where, nullptr);
      set.fail(set.find("tuning_seeds"), "tuning_seeds",
               "seeds " + range_text(own) + " overlap the confirmation seeds " + range_text(f.confirmation_seeds) +
                   ": the confirmation must use draws the tune never saw");
    }
  }

  void read_optimizer(const YAML::Node& node, TuningFile& f) const {
    static const std::vector<std::string> keys{"method", "max_evaluations", "global_evaluations", "initial_step",
                                               "relative_tolerance"};
    Map m(style_, node, "optimizer", &keys);
    TuningOptimizer& o = f.optimizer;
    const std::string method = text_or(m, "method", to_string(o.method));
    try {
      o.method = parse_tuning_method(method);
    } catch (const std::invalid_argument& e) {
      m.fail(m.find("method"), "method", e.what());
    }
    if (o.method == TuningMethod::kBobyqa && f.parameters.size() < 2)
      m.fail(m.find("method"), "method", "bobyqa needs two or more parameters (use subplex or cobyla for one)");
    if (const YAML::Node* n = m.find("max_evaluations"))
      o.max_evaluations = yaml_values::read_integer<int>(style_, *n, "optimizer.max_evaluations", "a count >= 1");
    if (o.max_evaluations < 1) m.fail(m.find("max_evaluations"), "max_evaluations", "must be >= 1");
    if (const YAML::Node* n = m.find("global_evaluations"))
      o.global_evaluations = yaml_values::read_integer<int>(style_, *n, "optimizer.global_evaluations", "a count >= 0");
    if (o.global_evaluations < 0) m.fail(m.find("global_evaluations"), "global_evaluations", "must be >= 0");
    o.initial_step = number_or(m, "initial_step", o.initial_step, "a step in (0, 1] of each range");
    if (!(o.initial_step > 0.0 && o.initial_step <= 1.0))
      m.fail(m.find("initial_step"), "initial_step", "must be in (0, 1] (a fraction of each range)");
    o.relative_tolerance = number_or(m, "relative_tolerance", o.relative_tolerance, "a tolerance > 0");
    if (!(o.relative_tolerance > 0.0)) m.fail(m.find("relative_tolerance"), "relative_tolerance", "must be > 0");
  }

  KeyPathStyle style_;
  std::string source_;
  std::string base_;
};

}  // namespace

std::string describe(const TuningRuns& runs) {
  std::ostringstream os;
  os << runs.solver << ", " << runs.weighting << ", " << runs.representation << ", uncertainty scale "
     << shortest_decimal(runs.uncertainty_scale);
  if (runs.tuning_seeds.count > 0) os << ", tuning seeds " << range_text(runs.tuning_seeds);
  return os.str();
}

SeedRange tuning_seeds_of(const TuningFile& file, const TuningRuns& set) {
  return set.tuning_seeds.count > 0 ? set.tuning_seeds : file.tuning_seeds;
}

std::string tuning_seeds_text(const TuningFile& file) {
  std::string own;
  for (std::size_t i = 0; i < file.runs.size(); ++i)
    if (file.runs[i].tuning_seeds.count > 0)
      own += (own.empty() ? "" : ", ") + (file.runs.size() > 1 ? "runs." + std::to_string(i) : std::string("runs")) +
             ": " + range_text(file.runs[i].tuning_seeds);
  return range_text(file.tuning_seeds) + (own.empty() ? "" : " (" + own + ")");
}

TuningFile parse_tuning_file(const std::string& text, const std::string& source_name,
                             const std::string& base_directory) {
  return Reader(source_name, base_directory).read(text);
}

TuningFile load_tuning_file(const std::string& path) {
  const std::string text = read_file(path, "tuning file", kMaxTuningFileBytes);
  std::string base = fs::path(path).parent_path().string();
  return parse_tuning_file(text, path, base.empty() ? "." : base);
}

}  // namespace quatasc::study
