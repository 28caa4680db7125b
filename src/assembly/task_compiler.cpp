#include <quatasc/assembly/task_compiler.hpp>

#include <cctype>
#include <stdexcept>

namespace quatasc::assembly {

Representation parse_representation(const std::string& name) {
  Representation r;
  r.name = name;
  if (name == "quaternion") return r;
  std::string upper = name;
  for (char& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  if (const auto sequence = geometry::parse_euler_sequence(upper)) {
    r.quaternion = false;
    r.sequence = *sequence;
    return r;
  }
  throw std::invalid_argument("unknown orientation representation '" + name +
                              "'; valid are [quaternion, or an Euler sequence: zyz, xyz, zxz, ...]");
}

task::ControlMode to_control_mode(OutputMode mode) {
  switch (mode) {
    case OutputMode::kPosition: return task::ControlMode::kPosition;
    case OutputMode::kVelocity: return task::ControlMode::kVelocity;
    case OutputMode::kForce: return task::ControlMode::kForce;
    case OutputMode::kTorque: return task::ControlMode::kTorque;
    case OutputMode::kFree: return task::ControlMode::kFree;
  }
  return task::ControlMode::kFree;
}

namespace {

void add_primitive(const TaskSpec& spec, const PrimitiveSpec& p, int index, const Representation& r,
                   chain::ChainBuilder& b) {
  try {
    switch (p.kind) {
      case PrimitiveKind::kFixed:
        b.fixed("fixed_" + std::to_string(index), p.pose.isometry());
        break;
      case PrimitiveKind::kTranslation:
        b.translation(p.name, p.axis);
        break;
      case PrimitiveKind::kRotation:
        b.rotation(p.name, p.axis);
        break;
      case PrimitiveKind::kQuaternion:
      case PrimitiveKind::kEuler: {
        // The one orientation element: declared as a quaternion or an Euler triple, it runs
        // in the representation asked for. Euler coordinates keep the declared names when
        // the declared sequence is the one run.
        if (r.quaternion) {
          b.quaternion(p.name);
        } else {
          std::array<std::string, 3> names{};
          if (p.kind == PrimitiveKind::kEuler && p.sequence == r.sequence) names = p.coordinates;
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
    return b.build(r.quaternion ? chain::Representation::kQuaternion : chain::Representation::kEuler);
  } catch (const std::invalid_argument& e) {
    throw TaskFileError(spec.source_file, 0, std::string("chain: ") + e.what());
  }
}

task::Task compile_task(const TaskSpec& spec, chain::FeatureChain chain, int num_joints,
                        const Eigen::Isometry3d& X_W_base, const Eigen::Isometry3d& X_flange_sensor) {
  const PrimitiveSpec* orientation = spec.orientation_primitive();
  int line = spec.o2_line;
  try {
    task::TaskBuilder b(std::move(chain), num_joints);
    b.robot_base(X_W_base).grasp(spec.X_F_o2.isometry()).sensor(X_flange_sensor);
    for (const auto& o : spec.outputs) {
      line = o.line;
      switch (o.kind) {
        case OutputKind::kCoordinate: b.feature_output(o.name, o.coordinate); break;
        case OutputKind::kJoint: b.joint_output(o.name, o.joint_index); break;
        case OutputKind::kAngularVelocity:
          if (orientation == nullptr)
            throw std::invalid_argument("output '" + o.name + "' needs a quaternion or Euler element in the chain");
          b.angular_velocity_output(o.name, orientation->name, o.component);
          break;
      }
    }
    return b.build();
  } catch (const std::invalid_argument& e) {
    throw TaskFileError(spec.source_file, line, std::string("task: ") + e.what());
  }
}

}  // namespace quatasc::assembly
