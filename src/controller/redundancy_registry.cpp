#include <quatasc/controller/redundancy_registry.hpp>

#include <quatasc/registry.hpp>

#include <cmath>
#include <stdexcept>

namespace quatasc::controller {

namespace detail {
// The built-in criteria (redundancy.cpp).
std::unique_ptr<Criterion> make_joint_limits(const CriterionSettings& s, const robot::RobotModel& model);
std::unique_ptr<Criterion> make_posture(const CriterionSettings& s, const robot::RobotModel& model);
std::unique_ptr<Criterion> make_manipulability(const CriterionSettings& s, const robot::RobotModel& model,
                                               const task::Task& task);
std::unique_ptr<Criterion> make_kinetic_energy(const robot::RobotModel& model);
}  // namespace detail

namespace {

// The built-in criteria: one line each.
Registry<CriterionEntry>& table() {
  static Registry<CriterionEntry> t(
      "redundancy criterion",
      {
          {"joint_limits", "away from the joint limits: down a barrier (u-l)^2/(4(u-q)(q-l)) per joint",
           [](const CriterionSettings& s, const robot::RobotModel& m, const task::Task&) {
             return detail::make_joint_limits(s, m);
           }},
          {"manipulability", "up the gradient of sqrt(det(A A^T)) of the active task rows (central differences)",
           [](const CriterionSettings& s, const robot::RobotModel& m, const task::Task& t) {
             return detail::make_manipulability(s, m, t);
           }},
          {"posture", "towards a given configuration q_ref: q_c = -k (q - q_ref)",
           [](const CriterionSettings& s, const robot::RobotModel& m, const task::Task&) {
             return detail::make_posture(s, m);
           }},
          {"kinetic_energy", "1/2 w qdot^T M(q) qdot: the least kinetic energy (the inertia weighting as a criterion)",
           [](const CriterionSettings&, const robot::RobotModel& m, const task::Task&) {
             return detail::make_kinetic_energy(m);
           }},
      });
  return t;
}

}  // namespace

const std::vector<CriterionEntry>& criteria() { return table().entries(); }

void register_criterion(CriterionEntry entry) {
  if (!entry.make) throw std::invalid_argument("register redundancy criterion: '" + entry.name + "' has no factory");
  table().add(std::move(entry));
}

bool has_criterion(const std::string& name) { return table().find(name) != nullptr; }

std::unique_ptr<Criterion> make_criterion(const std::string& name, const CriterionSettings& settings,
                                          const robot::RobotModel& model, const task::Task& task) {
  const CriterionEntry* e = table().find(name);
  if (e == nullptr)
    throw std::invalid_argument("unknown redundancy criterion '" + name + "'; valid criteria are [" +
                                table().joined(", ") + "]");
  if (!(settings.gain > 0.0) || !std::isfinite(settings.gain))
    throw std::invalid_argument("redundancy criterion '" + name + "': gain must be positive and finite");
  std::unique_ptr<Criterion> c = e->make(settings, model, task);
  if (!c) throw std::invalid_argument("redundancy criterion '" + name + "': the factory made nothing");
  return c;
}

std::vector<std::string> criterion_names() { return table().names(); }

std::string criterion_names_for_help() { return table().joined(" | "); }

}  // namespace quatasc::controller
