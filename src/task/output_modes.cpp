// The table of output modes (output_modes.hpp): the five built-ins, then registered ones.
// A deque, so that entries (and the names to_string() hands out) never move.

#include <quatasc/registry.hpp>
#include <quatasc/task/output_modes.hpp>

#include <deque>
#include <stdexcept>

namespace quatasc::task {

namespace {

std::deque<OutputModeEntry>& table() {
  // In ControlMode's order: the index is the enum's value.
  static std::deque<OutputModeEntry> t{
      {"free", "not constrained: no row (a rate-limited band when it has a limit)", {}, {true, true, true, true}},
      {"position",
       "ydot_d = ydot_ff + K_p (y_d - y); angular outputs: eq. (8)",
       {"position", "position_deg"},
       {true, true, true, true}},
      {"velocity", "ydot_d = ydot_d (the reference rate)", {"velocity", "velocity_deg"}, {true, true, true, true}},
      {"force", "ydot_d = K_f (F - F_d) along a translation coordinate [N]", {"force"}, {true, false, false, false}},
      {"torque", "ydot_d = K_f (tau - tau_d) about a rotation axis [N m]", {"torque"}, {false, true, false, true}},
  };
  return t;
}

std::string joined(const std::string& separator) {
  std::string out;
  for (const OutputModeEntry& e : table()) out += (out.empty() ? "" : separator) + e.name;
  return out;
}

}  // namespace

const OutputModeEntry& output_mode(ControlMode mode) {
  const auto i = static_cast<std::size_t>(mode);
  if (i >= table().size())
    throw std::invalid_argument("output mode " + std::to_string(i) + " is not in the table (" +
                                std::to_string(table().size()) + " modes)");
  return table()[i];
}

int output_mode_count() { return static_cast<int>(table().size()); }

std::vector<OutputModeEntry> output_modes() { return {table().begin(), table().end()}; }

std::vector<std::string> output_mode_names() {
  std::vector<std::string> out;
  for (const OutputModeEntry& e : table()) out.push_back(e.name);
  return out;
}

std::string output_mode_names_for_help() { return joined(" | "); }

bool has_output_mode(const std::string& name) {
  for (const OutputModeEntry& e : table())
    if (e.name == name) return true;
  return false;
}

ControlMode parse_output_mode(const std::string& name) {
  const std::deque<OutputModeEntry>& t = table();
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i].name == name) return static_cast<ControlMode>(i);
  throw std::invalid_argument("unknown output mode '" + name + "'; valid output modes are [" + joined(", ") + "]");
}

ModeLaw output_mode_law(ControlMode mode) noexcept {
  const auto i = static_cast<std::size_t>(mode);
  return i < table().size() ? table()[i].law : nullptr;
}

bool mode_applies(ControlMode mode, const Output& o) noexcept {
  const auto i = static_cast<std::size_t>(mode);
  const std::deque<OutputModeEntry>& t = table();
  if (i >= t.size()) return false;
  const ModeOutputs& m = t[i].outputs;
  switch (o.kind) {
    case OutputKind::kFeatureCoordinate: return o.translational ? m.translation : m.rotation;
    case OutputKind::kJointCoordinate: return m.joint;
    case OutputKind::kAngularVelocity: return m.angular_velocity;
  }
  return false;
}

ControlMode register_output_mode(OutputModeEntry entry) {
  const std::string who = "register output mode: '" + entry.name + "'";
  if (!Registry<OutputModeEntry>::valid_name(entry.name))
    throw std::invalid_argument("register output mode: name '" + entry.name + "' is not [a-z0-9_]+");
  if (has_output_mode(entry.name)) throw std::invalid_argument(who + " is registered already");
  if (!entry.law) throw std::invalid_argument(who + " has no law");
  if (entry.reference_keys.size() != 1)
    throw std::invalid_argument(who + " needs exactly one reference key (the task-file key of its reference)");
  const std::string& key = entry.reference_keys.front();
  if (!Registry<OutputModeEntry>::valid_name(key))
    throw std::invalid_argument(who + ": reference key '" + key + "' is not [a-z0-9_]+");
  for (const char* reserved : {"mode", "gain", "weight", "limit", "limit_deg", "priority"})
    if (key == reserved) throw std::invalid_argument(who + ": reference key '" + key + "' is an output option");
  const ModeOutputs& m = entry.outputs;
  if (m.angular_velocity)
    throw std::invalid_argument(who +
                                ": angular-velocity outputs share their group's quaternion reference, which only the "
                                "built-in modes update; a registered mode applies to scalar outputs only");
  if (!m.translation && !m.rotation && !m.joint) throw std::invalid_argument(who + " applies to no output");
  if (table().size() >= 255) throw std::invalid_argument(who + ": the table is full (255 modes)");
  table().push_back(std::move(entry));
  return static_cast<ControlMode>(table().size() - 1);
}

}  // namespace quatasc::task
