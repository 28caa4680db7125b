#include <quatasc/controller/weighting_registry.hpp>

#include <quatasc/registry.hpp>

#include <stdexcept>

namespace quatasc::controller {

namespace {

WeightingEntry built_in(Weighting w, const char* description) {
  return {to_string(w), description, [w](const robot::RobotModel& model) { return WeightingMatrix(model, w); }};
}

// The built-in weightings: one line each.
Registry<WeightingEntry>& table() {
  static Registry<WeightingEntry> t(
      "weighting",
      {
          built_in(Weighting::kIdentity, "M = I: the least joint speed"),
          built_in(Weighting::kPaper,
                   "M = diag(10, ..., 10, 1, 1, 1): rather the wrist (the last three joints) than the base (eq. 14)"),
          built_in(Weighting::kInertia, "M = M(q): the least kinetic energy"),
          built_in(Weighting::kVelocity, "M = diag(1/qdot_max^2): each joint's speed against its limit"),
      });
  return t;
}

}  // namespace

const std::vector<WeightingEntry>& weightings() { return table().entries(); }

void register_weighting(WeightingEntry entry) {
  if (entry.name == "diagonal")
    throw std::invalid_argument("register weighting: 'diagonal' is the task file's {diagonal: [...]}");
  if (!entry.make) throw std::invalid_argument("register weighting: '" + entry.name + "' has no factory");
  table().add(std::move(entry));
}

bool has_weighting(const std::string& name) { return table().find(name) != nullptr; }

void check_weighting(const std::string& name) { table().at(name); }

WeightingMatrix make_weighting(const std::string& name, const robot::RobotModel& model) {
  const WeightingEntry& e = table().at(name);
  WeightingMatrix M = e.make(model);
  M.set_name(e.name);
  return M;
}

std::vector<std::string> weighting_names() { return table().names(); }

std::string weighting_names_for_help() { return table().joined(" | "); }

}  // namespace quatasc::controller
