#include <quatasc/study/record.hpp>

#include <quatasc/assembly/run_summary.hpp>
#include <quatasc/study/metrics.hpp>
#include <quatasc/study/results.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

namespace quatasc::study {

std::string json_text(const Number& n) {
  if (!std::isfinite(n.value)) return "null";
  char buf[64];
  if (n.decimals < 0)
    std::snprintf(buf, sizeof buf, "%.9g", n.value);
  else
    std::snprintf(buf, sizeof buf, "%.*f", n.decimals, n.value);
  return buf;
}

double shown(const Number& n) {
  if (!std::isfinite(n.value)) return std::numeric_limits<double>::quiet_NaN();
  return std::strtod(json_text(n).c_str(), nullptr);
}

namespace {

struct JsonText {
  std::string operator()(std::monostate) const { return "null"; }
  std::string operator()(bool b) const { return b ? "true" : "false"; }
  std::string operator()(std::int64_t v) const { return std::to_string(v); }
  std::string operator()(std::uint64_t v) const { return std::to_string(v); }
  std::string operator()(const Number& n) const { return json_text(n); }
  std::string operator()(const std::string& s) const { return assembly::json_quote(s); }
  std::string operator()(const std::pair<Number, Number>& i) const {
    return "[" + json_text(i.first) + ", " + json_text(i.second) + "]";
  }
};

}  // namespace

std::string json_text(const Value& value) { return std::visit(JsonText{}, value); }

Record run_record(const Run& run, int joints) {
  Record r{{"run_index", std::int64_t{run.index}},
           {"solver", run.solver},
           {"weighting", run.resolution},
           {"representation", run.representation},
           {"seed", run.seed},
           {"uncertainty_scale", Number{run.uncertainty_scale}},
           {"success", run.success},
           {"reason", run.reason},
           {"crashed", run.crashed}};
  for (std::size_t i = 0; i < metrics().size(); ++i) {
    const Metric& m = metrics()[i];
    const double v = run.values.at(i);
    switch (m.kind) {
      case MetricKind::kReal: r.push_back({m.name, Number{v}}); break;
      case MetricKind::kFlag: r.push_back({m.name, v != 0.0}); break;
      case MetricKind::kCount: r.push_back({m.name, static_cast<std::int64_t>(v)}); break;
      case MetricKind::kPerJoint:
        for (int j = 0; j < joints; ++j)
          r.push_back(
              {std::string(m.name) + "_" + std::to_string(j + 1),
               Number{j < static_cast<int>(run.motion_joint.size()) ? run.motion_joint[static_cast<std::size_t>(j)]
                                                                    : 0.0}});
        break;
    }
  }
  return r;
}

Record cell_record(const Cell& c) {
  Record r{{"solver", c.solver},
           {"weighting", c.resolution},
           {"representation", c.representation},
           {"runs", std::int64_t{c.runs}},
           {"crashes", std::int64_t{c.crashes}},
           {"successes", std::int64_t{c.successes}},
           {"success_rate", Number{c.success_rate, 3}},
           {"success_ci", std::pair<Number, Number>{Number{c.success_ci.lo, 3}, Number{c.success_ci.hi, 3}}},
           {"metric_runs", std::int64_t{c.successes}},
           {"window_runs", std::int64_t{c.window_runs}},
           {"failures", c.failures}};
  for (const std::size_t i : cell_metrics())
    r.push_back({metrics()[i].name, Number{c.medians.at(i), metrics()[i].cell_decimals}});
  r.push_back({"qp_not_solved", std::int64_t{c.qp_not_solved}});
  return r;
}

Record paired_record(const PairedComparison& c) {
  const bool rate = c.metric == "success_rate";
  Record r{{"factor", c.factor}, {"a", c.a}, {"b", c.b}};
  for (const auto& [name, value] : {std::pair<const char*, const std::string*>{"solver", &c.solver},
                                    {"weighting", &c.resolution},
                                    {"representation", &c.representation}})
    if (!value->empty()) r.push_back({name, *value});
  r.push_back({"metric", c.metric});
  r.push_back({"n", std::int64_t{c.n}});
  r.push_back({"median_difference", Number{c.median_difference}});
  if (!rate) r.push_back({"hodges_lehmann", Number{c.hodges_lehmann}});
  r.push_back({"ci", std::pair<Number, Number>{Number{c.ci.lo}, Number{c.ci.hi}}});
  r.push_back({"interval", std::string(rate ? "newcombe_paired" : "hodges_lehmann")});
  r.push_back({"p_value", Number{c.p_value}});
  r.push_back({"test", std::string(rate ? "mcnemar_exact" : "wilcoxon_signed_rank")});
  return r;
}

}  // namespace quatasc::study
