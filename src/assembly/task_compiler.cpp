#include <quatasc/assembly/task_compiler.hpp>

#include <quatasc/solvers/hierarchy/hierarchy_solver.hpp>

#include <quatasc/controller/redundancy_registry.hpp>
#include <quatasc/controller/weighting_registry.hpp>
#include <quatasc/registry.hpp>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace quatasc::assembly {

namespace {

// quaternion, then the 12 Euler sequences; quaternion, zyz and xyz are the standard comparison's.
const Registry<RepresentationEntry>& representation_table() {
  static const Registry<RepresentationEntry> table = [] {
    std::vector<RepresentationEntry> t{{"quaternion", "one quaternion joint of 3 DOF (eq. 3): singularity-free", true}};
    for (const geometry::EulerSequence sequence : geometry::kAllEulerSequences) {
      std::string name = geometry::to_string(sequence);
      for (char& c : name) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      t.push_back({name,
                   "three rotation coordinates of the " + std::string(geometry::to_string(sequence)) +
                       " Euler sequence (singular where its middle angle aligns the outer axes)",
                   name == "zyz" || name == "xyz"});
    }
    return Registry<RepresentationEntry>("orientation representation", std::move(t));
  }();
  return table;
}

}  // namespace

const std::vector<RepresentationEntry>& representations() { return representation_table().entries(); }

std::vector<std::string> representation_names() { return representation_table().names(); }

bool has_representation(const std::string& name) { return representation_table().find(name) != nullptr; }

std::vector<std::string> standard_representations() {
  std::vector<std::string> names;
  for (const RepresentationEntry& e : representations())
    if (e.standard) names.push_back(e.name);
  return names;
}

std::string representation_names_for_help() { return representation_table().joined(" | "); }

Representation parse_representation(const std::string& name) {
  std::string lower = name;
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (representation_table().find(lower) == nullptr) representation_table().at(name);  // throws, listing them
  Representation r;
  r.name = name;
  if (lower == "quaternion") return r;
  std::string upper = lower;
  for (char& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  r.kind = chain::Representation::kEuler;
  r.sequence = *geometry::parse_euler_sequence(upper);
  return r;
}

Eigen::Vector3d nearest_euler_angles(geometry::EulerSequence sequence, const Eigen::Quaterniond& Q,
                                     const Eigen::Vector3d& current) {
  const auto wrap_near = [](double angle, double reference) {
    return reference + std::remainder(angle - reference, 2.0 * kPi);
  };
  const geometry::EulerDecomposition d = geometry::decompose_euler(sequence, Q, 1e-6);
  const std::array<int, 3> axes = geometry::euler_axes(sequence);
  if (d.singular) {
    // Only the combination of the outer angles is defined: keep the first, solve the last
    // from R_a2(ψ) = (R_a0(φ) R_a1(θ))⁻¹ R.
    Eigen::Vector3d a(current[0], d.angles[1], 0.0);
    const Eigen::Quaterniond rest = (Eigen::Quaterniond(Eigen::AngleAxisd(a[0], Eigen::Vector3d::Unit(axes[0]))) *
                                     Eigen::Quaterniond(Eigen::AngleAxisd(a[1], Eigen::Vector3d::Unit(axes[1]))))
                                        .conjugate() *
                                    Q.normalized();
    a[2] = wrap_near(2.0 * std::atan2(rest.vec()[axes[2]], rest.w()), current[2]);
    return a;
  }
  // The two branches of a regular orientation: (φ, θ, ψ) and (φ + π, −θ, ψ + π) for proper
  // sequences, (φ + π, π − θ, ψ + π) for Tait–Bryan ones.
  const Eigen::Vector3d& a = d.angles;
  const Eigen::Vector3d b(a[0] + kPi, geometry::is_proper(sequence) ? -a[1] : kPi - a[1], a[2] + kPi);
  Eigen::Vector3d best = a;
  double best_distance = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3d& c : {a, b}) {
    Eigen::Vector3d w;
    for (int k = 0; k < 3; ++k) w[k] = wrap_near(c[k], current[k]);
    const double distance = (w - current).squaredNorm();
    if (distance < best_distance) {
      best_distance = distance;
      best = w;
    }
  }
  return best;
}

namespace {

void add_primitive(const TaskSpec& spec, const PrimitiveSpec& p, int index, const Representation& r,
                   chain::ChainBuilder& b) {
  try {
    switch (p.kind) {
      case chain::ElementKind::kFixed: b.fixed("fixed_" + std::to_string(index), p.pose.isometry()); break;
      case chain::ElementKind::kTranslation: b.translation(p.name, p.axis); break;
      case chain::ElementKind::kRotation: b.rotation(p.name, p.axis); break;
      case chain::ElementKind::kQuaternion:
      case chain::ElementKind::kEuler: {
        // The one orientation element: declared as a quaternion or an Euler triple, it runs
        // in the representation asked for. Euler coordinates keep the declared names when
        // the declared sequence is the one run.
        if (r.is_quaternion()) {
          b.quaternion(p.name);
        } else {
          std::array<std::string, 3> names{};
          if (p.kind == chain::ElementKind::kEuler && p.sequence == r.sequence) names = p.coordinates;
          b.euler(p.name, r.sequence, Eigen::Vector3d::Zero(), chain::Role::kFeature, names);
        }
        break;
      }
    }
  } catch (const std::invalid_argument& e) {
    throw TaskFileError(spec.source_file, p.line, std::string("chain: ") + e.what());
  }
}

}  // namespace

chain::FeatureChain compile_chain(const TaskSpec& spec, const Representation& r) {
  chain::ChainBuilder b;
  b.world_to_o1(spec.X_W_o1.isometry());
  int index = 0;
  for (const auto& p : spec.chain.o1_f1) add_primitive(spec, p, index++, r, b);
  b.frame_f1();
  for (const auto& p : spec.chain.f1_f2) add_primitive(spec, p, index++, r, b);
  b.frame_f2();
  for (const auto& p : spec.chain.f2_o2) add_primitive(spec, p, index++, r, b);
  try {
    return b.build(r.kind);
  } catch (const std::invalid_argument& e) {
    throw TaskFileError(spec.source_file, 0, std::string("chain: ") + e.what());
  }
}

namespace {

// In an Euler representation the angular-velocity outputs become the Euler coordinates
// themselves (the classic iTaSC chain the paper compares against): the outputs on the two
// local axes other than the sequence's last axis map, in output order, to the first two
// angles (ZYZ: φ, θ with ψ free; XYZ: α, β with γ free); three angular outputs map to all
// three. Returns, per output, the Euler coordinate's name or "".
std::vector<std::string> euler_output_coordinates(const TaskSpec& spec, const chain::FeatureChain& chain,
                                                  const PrimitiveSpec* orientation) {
  std::vector<std::string> names(spec.outputs.size());
  if (orientation == nullptr || chain.representation() != chain::Representation::kEuler) return names;
  const chain::Element& e = chain.elements()[static_cast<std::size_t>(chain.element_index(orientation->name))];
  const int last_axis = geometry::euler_axes(e.sequence)[2];
  std::vector<int> angular;
  for (std::size_t i = 0; i < spec.outputs.size(); ++i)
    if (spec.outputs[i].kind == task::OutputKind::kAngularVelocity) angular.push_back(static_cast<int>(i));
  for (std::size_t k = 0; k < angular.size(); ++k) {
    const OutputSpec& o = spec.outputs[static_cast<std::size_t>(angular[k])];
    if (angular.size() < 3 && o.component == last_axis)
      throw TaskFileError(spec.source_file, o.line,
                          std::string("output '") + o.name + "': representation " + geometry::to_string(e.sequence) +
                              " leaves its last axis free, but this output constrains it");
    if (k < 3) names[static_cast<std::size_t>(angular[k])] = e.angle_names[k];
  }
  return names;
}

}  // namespace

task::Task compile_task(const TaskSpec& spec, chain::FeatureChain chain, int num_joints,
                        const Eigen::Isometry3d& X_W_base, const Eigen::Isometry3d& X_flange_sensor) {
  const PrimitiveSpec* orientation = spec.orientation_primitive();
  const std::vector<std::string> euler_coordinate = euler_output_coordinates(spec, chain, orientation);
  int line = spec.o2_line;
  try {
    task::TaskBuilder b(std::move(chain), num_joints);
    b.robot_base(X_W_base).grasp(spec.X_F_o2.isometry()).sensor(X_flange_sensor);
    for (const auto& o : spec.outputs) {
      line = o.line;
      switch (o.kind) {
        case task::OutputKind::kFeatureCoordinate: b.feature_output(o.name, o.coordinate); break;
        case task::OutputKind::kJointCoordinate: b.joint_output(o.name, o.joint_index); break;
        case task::OutputKind::kAngularVelocity: {
          if (orientation == nullptr)
            throw std::invalid_argument("output '" + o.name + "' needs a quaternion or Euler element in the chain");
          const std::string& coordinate = euler_coordinate[static_cast<std::size_t>(&o - spec.outputs.data())];
          if (!coordinate.empty())
            b.feature_output(o.name, coordinate);
          else
            b.angular_velocity_output(o.name, orientation->name, o.component);
          break;
        }
      }
    }
    return b.build();
  } catch (const std::invalid_argument& e) {
    throw TaskFileError(spec.source_file, line, std::string("task: ") + e.what());
  }
}

controller::WeightingMatrix make_weighting(const TaskSpec& spec, const std::string& override_name,
                                           const robot::RobotModel& model) {
  if (!override_name.empty()) return controller::make_weighting(override_name, model);
  const WeightingSpec& w = spec.control.weighting;
  try {
    if (w.name != "diagonal") return controller::make_weighting(w.name, model);
    return {model, Eigen::Map<const Eigen::VectorXd>(w.diagonal.data(), static_cast<Eigen::Index>(w.diagonal.size()))};
  } catch (const std::invalid_argument& e) {
    throw TaskFileError(spec.source_file, w.line, e.what());
  }
}

namespace {

// The most outputs with a rate limit in one state: the inequality rows the QP must hold.
int max_rate_limits(const TaskSpec& spec) {
  int most = 0;
  for (const StateSpec& s : spec.states) {
    int count = 0;
    for (const OutputModeSpec& m : s.outputs) count += m.limit.has_value();
    most = std::max(most, count);
  }
  return most;
}

}  // namespace

TaskSpec with_redundancy(TaskSpec spec, const std::vector<std::string>& criteria) {
  if (criteria.empty()) return spec;
  spec.control.redundancy.clear();
  for (const std::string& name : criteria) {
    if (!controller::has_criterion(name)) {
      std::string valid;
      for (const std::string& c : controller::criterion_names()) valid += (valid.empty() ? "" : ", ") + c;
      throw TaskFileError(spec.source_file, spec.control.line,
                          "unknown redundancy criterion '" + name + "'; valid criteria are [" + valid + "]");
    }
    RedundancySpec r;
    r.criterion = name;
    r.line = spec.control.line;
    spec.control.redundancy.push_back(std::move(r));
  }
  return spec;
}

int priority_levels(const TaskSpec& spec) {
  int most = 0;
  for (const OutputSpec& o : spec.outputs) most = std::max(most, o.priority.value_or(0));
  for (const StateSpec& s : spec.states)
    for (const OutputModeSpec& m : s.outputs) most = std::max(most, m.priority.value_or(0));
  return most;
}

controller::ControllerSettings controller_settings(const TaskSpec& spec, const std::string& solver) {
  controller::ControllerSettings settings;
  settings.sample_period = spec.control.period;
  settings.damper.margin = spec.limits.joint_margin;
  settings.max_rate_limits = max_rate_limits(spec);
  settings.priority_levels = priority_levels(spec);
  for (const RedundancySpec& r : spec.control.redundancy) {
    // robot.initial_q has one value per joint (the runner checks it against the URDF).
    if (r.target && spec.robot.initial_q.size() > 0 && r.target->size() != spec.robot.initial_q.size())
      throw TaskFileError(spec.source_file, r.line,
                          "control.redundancy: posture q has " + std::to_string(r.target->size()) +
                              " values; the robot has " + std::to_string(spec.robot.initial_q.size()) +
                              " joints (robot.initial_q)");
    controller::RedundancyTerm term;
    term.criterion = r.criterion;
    term.weight = r.weight;
    term.settings.gain = r.gain.value_or(1.0);
    if (r.criterion == "posture") term.settings.target = r.target.value_or(spec.robot.initial_q);
    settings.redundancy.push_back(std::move(term));
  }
  if (settings.priority_levels > 0 || !settings.redundancy.empty())
    settings.make_hierarchy = [backend = solver.empty() ? spec.control.solver : solver] {
      return solvers::make_hierarchy(backend);  // the name is checked when the controller is made
    };
  return settings;
}

}  // namespace quatasc::assembly
