// Loading a serial RobotModel from URDF with urdfdom (urdf::parseURDF).
//
// urdfdom does the XML and URDF parsing; this file only walks the parsed tree from the
// base link to the tip link, folds fixed joints into the next moving joint's origin and
// merges the mass of everything rigidly attached to a moving body into that body.

#include <quatasc/robot/urdf.hpp>

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <mutex>
#include <regex>
#include <sstream>

namespace quatasc::robot {
namespace {

// urdfdom reports its parse errors through console_bridge (to stderr by default). While a
// URDF is parsed, this handler collects them instead, so the program's output stays clean
// and the reason can go into the UrdfError message. console_bridge's handler is global,
// hence the mutex.
class CollectingHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level < console_bridge::CONSOLE_BRIDGE_LOG_WARN) return;
    if (!text_.empty()) text_ += "; ";
    text_ += text;
  }
  const std::string& text() const { return text_; }

 private:
  std::string text_;
};

std::mutex g_console_mutex;

urdf::ModelInterfaceSharedPtr parse_collecting(const std::string& xml, const std::string& file,
                                               std::string& messages) {
  std::lock_guard<std::mutex> lock(g_console_mutex);
  CollectingHandler handler;
  console_bridge::useOutputHandler(&handler);
  urdf::ModelInterfaceSharedPtr model;
  std::string thrown;
  try {
    model = urdf::parseURDF(xml);
  } catch (const std::exception& e) {
    thrown = e.what();
  }
  console_bridge::restorePreviousOutputHandler();
  messages = handler.text();
  if (!thrown.empty()) throw UrdfError(file + ": urdfdom failed: " + thrown + (messages.empty() ? "" : "; " + messages));
  return model;
}

// "file:line" of the element `<tag ... name="name"` in the source text, or "file" when it
// cannot be found; only used to point the reader at the right place in a message.
std::string where(const std::string& file, const std::string& xml, const std::string& tag,
                  const std::string& name) {
  // Escape the name for the regex (URDF names may hold '.', '+', ...).
  std::string escaped;
  for (char c : name) {
    if (std::string("\\^$.|?*+()[]{}").find(c) != std::string::npos) escaped += '\\';
    escaped += c;
  }
  const std::regex re("<" + tag + "\\b[^>]*\\bname\\s*=\\s*[\"']" + escaped + "[\"']");
  std::smatch match;
  if (!std::regex_search(xml, match, re)) return file;
  const auto offset = static_cast<std::size_t>(match.position(0));
  const auto line = 1 + std::count(xml.begin(), xml.begin() + static_cast<std::ptrdiff_t>(offset), '\n');
  return file + ":" + std::to_string(line);
}

Eigen::Isometry3d to_isometry(const urdf::Pose& pose) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::Quaterniond(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  X.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return X;
}

// Adds `link`'s inertial, located by X_body_link (pose of the link frame in the body
// frame), to `body`: masses add, the com is the mass-weighted mean, and inertias are
// moved to the common com with the parallel-axis theorem.
void merge_inertial(Inertial& body, const urdf::Link& link, const Eigen::Isometry3d& X_body_link) {
  if (!link.inertial || link.inertial->mass <= 0.0) return;
  const urdf::Inertial& in = *link.inertial;
  const Eigen::Isometry3d X_body_inertial = X_body_link * to_isometry(in.origin);
  Eigen::Matrix3d I_inertial;
  I_inertial << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  const Eigen::Matrix3d R = X_body_inertial.linear();
  const Eigen::Matrix3d I_add = R * I_inertial * R.transpose();
  const Eigen::Vector3d c_add = X_body_inertial.translation();
  const double m_add = in.mass;

  const double m = body.mass + m_add;
  const Eigen::Vector3d c = (body.mass * body.com + m_add * c_add) / m;
  auto shift = [](double mass, const Eigen::Vector3d& d) {
    return (mass * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose())).eval();
  };
  body.inertia = body.inertia + shift(body.mass, body.com - c) + I_add + shift(m_add, c_add - c);
  body.mass = m;
  body.com = c;
}

const char* joint_type_name(int type) {
  switch (type) {
    case urdf::Joint::REVOLUTE: return "revolute";
    case urdf::Joint::CONTINUOUS: return "continuous";
    case urdf::Joint::PRISMATIC: return "prismatic";
    case urdf::Joint::FLOATING: return "floating";
    case urdf::Joint::PLANAR: return "planar";
    case urdf::Joint::FIXED: return "fixed";
    default: return "unknown";
  }
}

RobotModel build_model(const std::string& xml, const std::string& file, const std::string& base_link,
                       const std::string& tip_link) {
  std::string messages;
  const urdf::ModelInterfaceSharedPtr urdf_model = parse_collecting(xml, file, messages);
  if (!urdf_model)
    throw UrdfError(file + ": not a valid URDF document (urdfdom: " +
                    (messages.empty() ? std::string("no reason given") : messages) + ")");

  const urdf::LinkConstSharedPtr base = urdf_model->getLink(base_link);
  if (!base) throw UrdfError(file + ": base link '" + base_link + "' not found (no <link name=\"" + base_link + "\">)");
  const urdf::LinkConstSharedPtr tip = urdf_model->getLink(tip_link);
  if (!tip) throw UrdfError(file + ": tip link '" + tip_link + "' not found (no <link name=\"" + tip_link + "\">)");

  // Path tip -> base through parent joints; reaching the root first means the tip is not
  // a descendant of the base, so base -> tip is not a serial chain.
  std::vector<urdf::JointConstSharedPtr> path;
  for (urdf::LinkConstSharedPtr link = tip; link->name != base_link;) {
    const urdf::JointConstSharedPtr parent_joint = link->parent_joint;
    if (!parent_joint)
      throw UrdfError(file + ": link '" + tip_link + "' is not a descendant of link '" + base_link +
                      "' (walking up from '" + tip_link + "' ends at the root link '" + link->name +
                      "'), so " + base_link + " -> " + tip_link + " is not a serial chain");
    path.push_back(parent_joint);
    link = urdf_model->getLink(parent_joint->parent_link_name);
  }
  std::reverse(path.begin(), path.end());

  RobotModel model;
  model.name = urdf_model->getName();
  model.base_link = base_link;
  model.tip_link = tip_link;
  model.source_file = file;

  // Which moving body (joint index, -1 = base) each path link belongs to.
  std::map<std::string, int> path_body;
  path_body[base_link] = -1;
  Eigen::Isometry3d X_acc = Eigen::Isometry3d::Identity();  // fixed joints since the last moving one
  for (const urdf::JointConstSharedPtr& uj : path) {
    // Only built for a message: the regex search is far slower than the rest of loading.
    const auto at = [&] { return where(file, xml, "joint", uj->name); };
    const Eigen::Isometry3d X_origin = to_isometry(uj->parent_to_joint_origin_transform);
    if (uj->type == urdf::Joint::FIXED) {
      X_acc = X_acc * X_origin;
      path_body[uj->child_link_name] = model.dof() - 1;
      continue;
    }
    Joint joint;
    joint.name = uj->name;
    switch (uj->type) {
      case urdf::Joint::REVOLUTE: joint.type = JointType::kRevolute; break;
      case urdf::Joint::CONTINUOUS: joint.type = JointType::kContinuous; break;
      case urdf::Joint::PRISMATIC: joint.type = JointType::kPrismatic; break;
      default:
        throw UrdfError(at() + ": joint '" + uj->name + "': type '" + joint_type_name(uj->type) +
                        "' is not supported on the chain " + base_link + " -> " + tip_link +
                        " (supported: revolute, continuous, prismatic, fixed)");
    }
    const Eigen::Vector3d axis(uj->axis.x, uj->axis.y, uj->axis.z);
    // urdfdom 3 keeps the axis as written: it neither normalises nor rejects a zero axis,
    // and an <axis/> without xyz reads as (0, 0, 0). So the check is here.
    if (!axis.allFinite() || axis.norm() < 1e-9) {
      std::ostringstream text;
      text << at() << ": joint '" << uj->name << "': <axis xyz=\"" << axis.x() << " " << axis.y() << " "
           << axis.z() << "\"> has zero length (an <axis> without xyz reads as zero too); "
           << "a moving joint needs a non-zero axis";
      throw UrdfError(text.str());
    }
    joint.axis = axis.normalized();
    joint.X_parent_joint = X_acc * X_origin;
    X_acc.setIdentity();
    if (uj->limits) {
      if (joint.type != JointType::kContinuous) {
        joint.lower = uj->limits->lower;
        joint.upper = uj->limits->upper;
        if (!(joint.lower <= joint.upper))
          throw UrdfError(at() + ": joint '" + uj->name + "': <limit lower=" + std::to_string(joint.lower) +
                          " upper=" + std::to_string(joint.upper) + ">: lower must not exceed upper");
      }
      // URDF requires velocity and effort; 0 is read as "not given" (unlimited), since a
      // zero limit would lock the joint, which no robot description means.
      if (uj->limits->velocity > 0.0) joint.velocity_limit = uj->limits->velocity;
      if (uj->limits->effort > 0.0) joint.effort_limit = uj->limits->effort;
    }
    model.joints.push_back(joint);
    path_body[uj->child_link_name] = model.dof() - 1;
  }
  model.X_last_tip = X_acc;

  // Mass: every link in the base's subtree joins the body of its nearest path ancestor.
  // Branches off the chain (tool changers, sensors, fingers) are rigid at their zero
  // position: their joints are not part of the model.
  struct Item {
    urdf::LinkConstSharedPtr link;
    int body;
    Eigen::Isometry3d X_body_link;
  };
  std::vector<Item> stack{{base, -1, Eigen::Isometry3d::Identity()}};
  while (!stack.empty()) {
    const Item item = stack.back();
    stack.pop_back();
    Inertial& body = item.body < 0 ? model.base_body : model.joints[static_cast<std::size_t>(item.body)].body;
    merge_inertial(body, *item.link, item.X_body_link);
    for (const urdf::JointSharedPtr& child_joint : item.link->child_joints) {
      const urdf::LinkConstSharedPtr child = urdf_model->getLink(child_joint->child_link_name);
      const auto on_path = path_body.find(child->name);
      const bool moving_on_path = on_path != path_body.end() && child_joint->type != urdf::Joint::FIXED;
      if (moving_on_path)
        stack.push_back({child, on_path->second, Eigen::Isometry3d::Identity()});
      else
        stack.push_back({child, item.body, item.X_body_link * to_isometry(child_joint->parent_to_joint_origin_transform)});
    }
  }
  return model;
}

}  // namespace

RobotModel load_urdf(const std::string& file, const std::string& base_link, const std::string& tip_link) {
  std::ifstream in(file);
  if (!in) throw UrdfError(file + ": cannot open the URDF file (does it exist and is it readable?)");
  std::ostringstream text;
  text << in.rdbuf();
  return build_model(text.str(), file, base_link, tip_link);
}

RobotModel load_urdf_string(const std::string& xml, const std::string& base_link, const std::string& tip_link,
                            const std::string& name_for_messages) {
  return build_model(xml, name_for_messages, base_link, tip_link);
}

}  // namespace quatasc::robot
