#include "task_file_reader.hpp"

#include <quatasc/geometry/euler.hpp>

#include "yaml/map_reader.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <sstream>

namespace quatasc::assembly::detail {

namespace {

using yaml_values::lower;

std::vector<std::string> sequence_names() {
  std::vector<std::string> names;
  for (geometry::EulerSequence s : geometry::kAllEulerSequences) names.emplace_back(geometry::to_string(s));
  return names;
}

}  // namespace

std::string join(const std::string& context, std::string_view key) {
  if (context.empty()) return std::string(key);
  const char last = context.back();
  const bool path = std::isalnum(static_cast<unsigned char>(last)) || last == '_' || last == ']';
  return context + (path ? "." : ": ") + std::string(key);
}

std::string list_text(const std::vector<std::string>& items) {
  // A task may have thousands of states; a message lists the first ones.
  constexpr std::size_t kShown = 24;
  std::string out = "[";
  for (std::size_t i = 0; i < items.size() && i < kShown; ++i) {
    if (i) out += ", ";
    out += items[i];
  }
  if (items.size() > kShown) out += ", ... (" + std::to_string(items.size() - kShown) + " more)";
  return out + "]";
}

std::string number_text(double value) {
  std::ostringstream s;
  s.imbue(std::locale::classic());
  s << value;
  return s.str();
}

void TaskFileStyle::fail(const yaml_values::ReadError& e) const {
  using yaml_values::describe;
  using yaml_values::ReadProblem;
  const std::string& ctx = e.where;
  std::string message;
  switch (e.problem) {
    case ReadProblem::kNotAMap: message = ctx + ": expected a map, got " + describe(e.node); break;
    case ReadProblem::kKeyNotPlain: message = ctx + ": keys must be plain names, got " + describe(e.node); break;
    case ReadProblem::kDuplicateKey: message = join(ctx, e.key) + ": duplicate key"; break;
    case ReadProblem::kUnknownKey:
      message = ctx + ": unknown key '" + e.key + "'; valid keys are " + list_text(e.keys);
      break;
    case ReadProblem::kMissingKey: message = ctx + ": missing field '" + e.key + "'"; break;
    case ReadProblem::kQuotedNumber:
      message = ctx + ": expected a number, got the quoted string \"" + e.node.Scalar() + "\"";
      break;
    case ReadProblem::kNotFinite: message = ctx + ": '" + e.node.Scalar() + "' is not a finite number"; break;
    case ReadProblem::kOutOfRange: message = ctx + ": '" + e.node.Scalar() + "' is out of the range of a double"; break;
    case ReadProblem::kNotANumber: message = ctx + ": expected a number, got " + describe(e.node); break;
    case ReadProblem::kNotAnInteger: message = ctx + ": expected an integer, got " + describe(e.node); break;
    case ReadProblem::kNotABoolean: message = ctx + ": expected true or false, got " + describe(e.node); break;
    case ReadProblem::kInvalid: message = (e.key.empty() ? ctx : join(ctx, e.key)) + ": " + e.why; break;
  }
  throw TaskFileError(file, e.line, message);
}

void Reader::fail(int line, const std::string& message) const { throw TaskFileError(style_.file, line, message); }

int Reader::line_of(const YAML::Node& node) { return yaml_values::line_of(node); }

std::string Reader::describe(const YAML::Node& node) { return yaml_values::describe(node); }

MapView Reader::map(const YAML::Node& node, const std::string& context,
                    std::initializer_list<std::string_view> allowed) const {
  std::vector<std::string> list;
  for (std::string_view a : allowed) list.emplace_back(a);
  return map(node, context, list);
}

// Key by key, in file order, as a reader would meet them: the first bad key is named.
MapView Reader::map(const YAML::Node& node, const std::string& context, const std::vector<std::string>& allowed) const {
  return MapView(style_, node, context, allowed.empty() ? nullptr : &allowed);
}

const YAML::Node& Reader::require(const MapView& map, std::string_view key) const { return map.require(key); }

std::string_view Reader::one_of(const MapView& map, std::initializer_list<std::string_view> keys) const {
  std::vector<std::string> names;
  std::string_view found;
  int count = 0;
  for (std::string_view k : keys) {
    names.emplace_back(k);
    if (map.has(k)) {
      if (count++ == 0) found = k;
    }
  }
  if (count != 1) {
    const int line = count == 0 ? map.line() : map.key_line(found);
    fail(line, map.context() + ": give exactly one of " + list_text(names));
  }
  return found;
}

void Reader::require_sequence(const YAML::Node& node, const std::string& context) const {
  if (!node.IsSequence()) fail(line_of(node), context + ": expected a sequence, got " + describe(node));
}

double Reader::number(const YAML::Node& node, const std::string& context) const {
  return yaml_values::read_number(style_, node, context, "a number");
}

double Reader::positive(const YAML::Node& node, const std::string& context) const {
  const double v = number(node, context);
  if (!(v > 0.0)) fail(line_of(node), context + ": must be positive, got " + number_text(v));
  return v;
}

int Reader::integer(const YAML::Node& node, const std::string& context) const {
  return yaml_values::read_integer<int>(style_, node, context, "an integer");
}

bool Reader::boolean(const YAML::Node& node, const std::string& context) const {
  return yaml_values::read_boolean(style_, node, context);
}

std::string Reader::text(const YAML::Node& node, const std::string& context) const {
  if (!node.IsScalar() || node.Scalar().empty())
    fail(line_of(node), context + ": expected a text value, got " + describe(node));
  return node.Scalar();
}

std::string Reader::identifier(const YAML::Node& node, const std::string& context) const {
  if (!node.IsScalar()) fail(line_of(node), context + ": expected a name, got " + describe(node));
  const std::string& s = node.Scalar();
  bool ok = !s.empty() && s.size() <= 64 && (std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_');
  for (char c : s) ok = ok && (std::isalnum(static_cast<unsigned char>(c)) || c == '_');
  if (!ok)
    fail(line_of(node), context + ": " + describe(node) +
                            " is not a name (letters, digits and '_', starting with a letter or '_', at most 64)");
  return s;
}

int Reader::choice(const YAML::Node& node, const std::string& context, const std::vector<std::string>& choices) const {
  if (node.IsScalar()) {
    for (std::size_t i = 0; i < choices.size(); ++i)
      if (node.Scalar() == choices[i]) return static_cast<int>(i);
  }
  fail(line_of(node), context + ": unknown value " + describe(node) + "; valid values are " + list_text(choices));
}

std::vector<double> Reader::numbers(const YAML::Node& node, const std::string& context, std::size_t count) const {
  if (!node.IsSequence() || (count != 0 && node.size() != count))
    fail(line_of(node), context + ": expected a sequence of " + (count ? std::to_string(count) + " " : "") +
                            "numbers, got " +
                            (node.IsSequence() ? std::to_string(node.size()) + " values" : describe(node)));
  std::vector<double> out;
  out.reserve(node.size());
  for (std::size_t i = 0; i < node.size(); ++i) out.push_back(number(node[i], context + "[" + std::to_string(i) + "]"));
  return out;
}

Eigen::Vector3d Reader::vector3(const YAML::Node& node, const std::string& context) const {
  const std::vector<double> v = numbers(node, context, 3);
  return Eigen::Vector3d(v[0], v[1], v[2]);
}

Eigen::Vector3d Reader::axis(const YAML::Node& node, const std::string& context) const {
  if (node.IsScalar()) {
    if (node.Scalar() == "x") return Eigen::Vector3d::UnitX();
    if (node.Scalar() == "y") return Eigen::Vector3d::UnitY();
    if (node.Scalar() == "z") return Eigen::Vector3d::UnitZ();
    fail(line_of(node), context + ": expected x, y, z or a unit vector [ax, ay, az], got " + describe(node));
  }
  const Eigen::Vector3d a = vector3(node, context);
  const double n = a.norm();
  if (n < 1e-12) fail(line_of(node), context + ": the axis is zero; give a unit vector");
  // Written unit vectors are rounded (0.7071); 1e-3 accepts that and rejects real mistakes.
  if (std::abs(n - 1.0) > 1e-3) {
    const Eigen::Vector3d u = a / n;
    fail(line_of(node), context + ": the axis has length " + number_text(n) + ", not 1; give a unit vector, e.g. [" +
                            number_text(u.x()) + ", " + number_text(u.y()) + ", " + number_text(u.z()) + "]");
  }
  return a / n;
}

std::optional<double> Reader::angle(const MapView& map, std::string_view key, double bound, const char* unit) const {
  const std::string deg_key = std::string(key) + "_deg";
  const YAML::Node* rad = map.find(key);
  const YAML::Node* deg = map.find(deg_key);
  if (rad && deg)
    fail(map.key_line(deg_key),
         map.context() + ": give either '" + std::string(key) + "' [" + unit + "] or '" + deg_key + "', not both");
  if (deg) return number(*deg, join(map.context(), deg_key)) * kDegToRad;
  if (!rad) return std::nullopt;
  const std::string ctx = join(map.context(), key);
  const double v = number(*rad, ctx);
  if (std::abs(v) > bound)
    fail(line_of(*rad), ctx + ": " + number_text(v) + " is outside [-" + number_text(bound) + ", " +
                            number_text(bound) + "] " + unit + "; use " + deg_key + " for degrees or give radians");
  return v;
}

std::optional<Eigen::Vector3d> Reader::angles3(const MapView& map, std::string_view key) const {
  const std::string deg_key = std::string(key) + "_deg";
  const YAML::Node* rad = map.find(key);
  const YAML::Node* deg = map.find(deg_key);
  if (rad && deg)
    fail(map.key_line(deg_key),
         map.context() + ": give either '" + std::string(key) + "' [rad] or '" + deg_key + "', not both");
  if (deg) return vector3(*deg, join(map.context(), deg_key)) * kDegToRad;
  if (!rad) return std::nullopt;
  const std::string ctx = join(map.context(), key);
  const Eigen::Vector3d v = vector3(*rad, ctx);
  for (int i = 0; i < 3; ++i)
    if (std::abs(v[i]) > kRadianBound)
      fail(line_of(*rad), ctx + ": " + number_text(v[i]) + " is outside [-2pi, 2pi] rad; use " + deg_key +
                              " for degrees or give radians");
  return v;
}

geometry::EulerSequence Reader::euler_sequence(const YAML::Node& node, const std::string& context) const {
  if (node.IsScalar())
    if (auto seq = geometry::parse_euler_sequence(node.Scalar())) return *seq;
  fail(line_of(node),
       context + ": unknown Euler sequence " + describe(node) + "; valid sequences are " + list_text(sequence_names()));
}

OrientationSpec Reader::orientation(const YAML::Node& node, const std::string& context) const {
  if (node.IsScalar() && node.Scalar() == "identity") return OrientationSpec{};
  const MapView m = map(node, context, {"euler", "angles", "angles_deg", "quaternion_wxyz"});
  const std::string_view form = one_of(m, {"euler", "quaternion_wxyz"});
  if (form == "euler") {
    const geometry::EulerSequence seq = euler_sequence(*m.find("euler"), join(context, "euler"));
    const std::optional<Eigen::Vector3d> a = angles3(m, "angles");
    if (!a) fail(m.line(), context + ": missing field 'angles' [rad] or 'angles_deg'");
    return orientation_from_euler(seq, *a);
  }
  if (m.has("angles") || m.has("angles_deg"))
    fail(m.line(), context + ": angles belong to an Euler orientation, not to quaternion_wxyz");
  const YAML::Node& qn = *m.find("quaternion_wxyz");
  const std::string ctx = join(context, "quaternion_wxyz");
  const std::vector<double> c = numbers(qn, ctx, 4);
  const Eigen::Quaterniond q(c[0], c[1], c[2], c[3]);
  const double n = q.norm();
  if (n < 1e-12) fail(line_of(qn), ctx + ": the quaternion is zero");
  if (std::abs(n - 1.0) > 1e-3)
    fail(line_of(qn), ctx + ": the quaternion has norm " + number_text(n) + ", not 1 (order is [w, x, y, z])");
  return orientation_from_quaternion(q);
}

PoseSpec Reader::pose(const YAML::Node& node, const std::string& context, bool allow_inverse) const {
  const MapView m = allow_inverse ? map(node, context, {"position", "orientation", "inverse"})
                                  : map(node, context, {"position", "orientation"});
  PoseSpec pose;
  if (const YAML::Node* p = m.find("position")) pose.position = vector3(*p, join(context, "position"));
  if (const YAML::Node* o = m.find("orientation")) pose.orientation = orientation(*o, join(context, "orientation"));
  if (const YAML::Node* inv = m.find("inverse"); inv && boolean(*inv, join(context, "inverse"))) {
    // The numbers give the previous frame in the next one; the chain wants the converse.
    const Eigen::Isometry3d X = pose.isometry().inverse();
    pose.orientation = orientation_from_quaternion(Eigen::Quaterniond(X.linear()));
    pose.position = X.translation();
  }
  return pose;
}

int priority(const Reader& reader, const YAML::Node& node, const std::string& context) {
  const int p = reader.integer(node, context);
  if (p < 1 || p > kMaxPriority)
    reader.fail(Reader::line_of(node), context + ": expected a priority level from 1 (the most important) to " +
                                           std::to_string(kMaxPriority) + ", got " + std::to_string(p));
  return p;
}

}  // namespace quatasc::assembly::detail
