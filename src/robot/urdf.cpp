// Loading a serial RobotModel from URDF with urdfdom (urdf::parseURDF).
//
// urdfdom does the XML and URDF parsing; this file only walks the parsed tree from the
// base link to the tip link, folds fixed joints into the next moving joint's origin and
// merges the mass of everything rigidly attached to a moving body into that body.

#include <quatasc/robot/urdf.hpp>

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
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
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) error_ = true;
    if (!text_.empty()) text_ += "; ";
    text_ += text;
  }
  const std::string& text() const { return text_; }
  bool error() const { return error_; }

 private:
  std::string text_;
  bool error_ = false;
};

std::mutex g_console_mutex;

urdf::ModelInterfaceSharedPtr parse_collecting(const std::string& xml, const std::string& file, std::string& messages) {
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
  // urdfdom logs some errors (e.g. a mass that is not a number) and still returns a model
  // with the value left at zero; an error is an error.
  if (model && handler.error()) model.reset();
  if (!thrown.empty())
    throw UrdfError(file + ": urdfdom failed: " + thrown + (messages.empty() ? "" : "; " + messages));
  return model;
}

// "file:line" of the element `<tag ... name="name"` in the source text, or "file" when it
// cannot be found; only used to point the reader at the right place in a message. A plain
// scan, not std::regex: libstdc++'s regex recurses per character and overflows the stack
// on a megabyte-long attribute.
std::string where(const std::string& file, const std::string& xml, const std::string& tag, const std::string& name) {
  const auto is_space = [](char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; };
  const std::string open = "<" + tag;
  for (std::size_t at = xml.find(open); at != std::string::npos; at = xml.find(open, at + 1)) {
    std::size_t i = at + open.size();
    if (i >= xml.size() || !is_space(xml[i])) continue;
    const std::size_t end = xml.find('>', i);
    if (end == std::string::npos) break;
    for (std::size_t n = xml.find("name", i); n != std::string::npos && n < end; n = xml.find("name", n + 1)) {
      if (!is_space(xml[n - 1])) continue;
      std::size_t k = n + 4;
      while (k < end && is_space(xml[k])) ++k;
      if (k >= end || xml[k] != '=') continue;
      ++k;
      while (k < end && is_space(xml[k])) ++k;
      if (k >= end || (xml[k] != '"' && xml[k] != '\'')) continue;
      const char quote = xml[k];
      if (xml.compare(k + 1, name.size(), name) != 0 || k + 1 + name.size() >= xml.size() ||
          xml[k + 1 + name.size()] != quote)
        continue;
      const auto line = 1 + std::count(xml.begin(), xml.begin() + static_cast<std::ptrdiff_t>(at), '\n');
      return file + ":" + std::to_string(line);
    }
    at = end;
  }
  return file;
}

// Rejects documents nested deeper than kMaxXmlDepth before urdfdom sees them: its TinyXML
// takes time quadratic in the depth (minutes at 100 000), and no URDF nests beyond ~5.
constexpr int kMaxXmlDepth = 1000;
void check_xml_depth(const std::string& xml, const std::string& file) {
  int depth = 0;
  std::size_t line = 1;
  for (std::size_t i = 0; i < xml.size(); ++i) {
    if (xml[i] == '\n') ++line;
    if (xml[i] != '<') continue;
    const auto skip_to = [&](const char* end) {
      const std::size_t e = xml.find(end, i);
      const std::size_t stop = e == std::string::npos ? xml.size() : e;
      line += static_cast<std::size_t>(std::count(xml.begin() + static_cast<std::ptrdiff_t>(i),
                                                  xml.begin() + static_cast<std::ptrdiff_t>(stop), '\n'));
      i = stop;
    };
    if (xml.compare(i, 4, "<!--") == 0) {
      skip_to("-->");
      continue;
    }
    if (xml.compare(i, 2, "<?") == 0 || xml.compare(i, 2, "<!") == 0) {
      skip_to(">");
      continue;
    }
    if (xml.compare(i, 2, "</") == 0) {
      --depth;
      skip_to(">");
      continue;
    }
    // An opening tag: find its '>' outside quoted attribute values.
    char quote = 0;
    std::size_t k = i + 1;
    for (; k < xml.size(); ++k) {
      const char c = xml[k];
      if (c == '\n') ++line;
      if (quote) {
        if (c == quote) quote = 0;
      } else if (c == '"' || c == '\'')
        quote = c;
      else if (c == '>')
        break;
    }
    if (k >= xml.size() || xml[k - 1] != '/') ++depth;
    if (depth > kMaxXmlDepth)
      throw UrdfError(file + ":" + std::to_string(line) + ": XML elements nested deeper than " +
                      std::to_string(kMaxXmlDepth) + " levels; not a URDF");
    i = k;
  }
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
std::string num(double v) {
  std::ostringstream text;
  text << v;
  return text.str();
}

// Checks a link's <inertial>: finite, non-negative mass; finite inertia that is positive
// semi-definite. Principal moments that break the triangle inequality (no rigid body has
// them) are refused with options.strict, else reported as a warning.
void check_inertial(const urdf::Link& link, const std::string& file, const std::string& xml,
                    const UrdfOptions& options) {
  if (!link.inertial) return;
  const urdf::Inertial& in = *link.inertial;
  const auto prefix = [&] { return where(file, xml, "link", link.name) + ": link '" + link.name + "': <inertial>: "; };
  const auto fail = [&](const std::string& what) { throw UrdfError(prefix() + what); };
  if (!std::isfinite(in.mass) || in.mass < 0.0 || in.mass > 1e9)
    fail("<mass value=" + num(in.mass) + ">: must be finite, non-negative and at most 1e9 kg");
  Eigen::Matrix3d I;
  I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  if (!I.allFinite() || I.cwiseAbs().maxCoeff() > 1e9) fail("<inertia>: values must be finite and at most 1e9 kg m^2");
  const Eigen::Vector3d p = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(I, Eigen::EigenvaluesOnly).eigenvalues();
  const double tol = 1e-9 * std::max(1.0, p.cwiseAbs().maxCoeff());
  std::ostringstream moments;
  moments << "principal moments (" << p(0) << ", " << p(1) << ", " << p(2) << ") kg m^2";
  if (p.minCoeff() < -tol) fail("<inertia>: " + moments.str() + " must be non-negative");
  if (p(0) + p(1) < p(2) - tol) {  // ascending: the two smallest against the largest
    std::ostringstream what;
    what << "<inertia>: " << moments.str() << " break the triangle inequality (" << p(0) << " + " << p(1) << " < "
         << p(2) << "), so they are not the inertia of a rigid body";
    if (options.strict) fail(what.str() + " (refused by the strict load)");
    if (options.warnings) options.warnings->push_back(prefix() + what.str() + "; loaded as written");
  }
}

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

// The values of every joint (also those off the chain) and the tree: urdfdom keeps the
// last of several parent joints of a link and takes numbers as written.
void check_joints(const urdf::ModelInterface& urdf_model, const std::string& file, const std::string& xml) {
  std::map<std::string, std::string> parent_of;  // child link -> joint
  for (const auto& [name, uj] : urdf_model.joints_) {
    const auto at = [&, &name = name] { return where(file, xml, "joint", name); };
    const auto [it, fresh] = parent_of.emplace(uj->child_link_name, name);
    if (!fresh)
      throw UrdfError(at() + ": joint '" + name + "': link '" + uj->child_link_name +
                      "' already has the parent joint '" + it->second + "'; a link has at most one parent");
    const urdf::Pose& o = uj->parent_to_joint_origin_transform;
    const Eigen::Vector3d xyz(o.position.x, o.position.y, o.position.z);
    const Eigen::Vector4d quat(o.rotation.w, o.rotation.x, o.rotation.y, o.rotation.z);
    if (!xyz.allFinite() || xyz.cwiseAbs().maxCoeff() > 1e6 || !quat.allFinite()) {
      std::ostringstream text;
      text << at() << ": joint '" << name << "': <origin xyz=\"" << xyz.x() << " " << xyz.y() << " " << xyz.z()
           << "\">: must be finite and within 1e6 m";
      throw UrdfError(text.str());
    }
    const Eigen::Vector3d axis(uj->axis.x, uj->axis.y, uj->axis.z);
    if (!axis.allFinite() || axis.cwiseAbs().maxCoeff() > 1e6) {
      std::ostringstream text;
      text << at() << ": joint '" << name << "': <axis xyz=\"" << axis.x() << " " << axis.y() << " " << axis.z()
           << "\">: components must be finite and within 1e6";
      throw UrdfError(text.str());
    }
    if (uj->limits && (!(uj->limits->velocity >= 0.0) || !(uj->limits->effort >= 0.0)))
      throw UrdfError(at() + ": joint '" + name + "': <limit velocity=" + num(uj->limits->velocity) +
                      " effort=" + num(uj->limits->effort) + ">: must not be negative");
  }
}

// The joints from base to tip: the path tip -> base through parent joints, reversed.
std::vector<urdf::JointConstSharedPtr> chain_path(const urdf::ModelInterface& urdf_model,
                                                  const urdf::LinkConstSharedPtr& tip, const std::string& file,
                                                  const std::string& xml, const std::string& base_link,
                                                  const std::string& tip_link) {
  // Path tip -> base through parent joints; reaching the root first means the tip is not
  // a descendant of the base, so base -> tip is not a serial chain.
  std::vector<urdf::JointConstSharedPtr> path;
  std::set<std::string> visited;
  for (urdf::LinkConstSharedPtr link = tip; link->name != base_link;) {
    if (!visited.insert(link->name).second)
      throw UrdfError(where(file, xml, "link", link->name) + ": link '" + link->name +
                      "' is its own ancestor (the parent joints form a cycle), so " + base_link + " -> " + tip_link +
                      " is not a serial chain");
    const urdf::JointConstSharedPtr parent_joint = link->parent_joint;
    if (!parent_joint)
      throw UrdfError(file + ": link '" + tip_link + "' is not a descendant of link '" + base_link +
                      "' (walking up from '" + tip_link + "' ends at the root link '" + link->name + "'), so " +
                      base_link + " -> " + tip_link + " is not a serial chain");
    path.push_back(parent_joint);
    link = urdf_model.getLink(parent_joint->parent_link_name);
  }
  std::reverse(path.begin(), path.end());
  return path;
}

// A moving joint of the chain (revolute, continuous, prismatic) as the model's Joint.
Joint moving_joint(const urdf::Joint& uj, const Eigen::Isometry3d& X_parent_joint, const std::string& file,
                   const std::string& xml, const std::string& base_link, const std::string& tip_link) {
  // Only built for a message: the regex search is far slower than the rest of loading.
  const auto at = [&] { return where(file, xml, "joint", uj.name); };
  Joint joint;
  joint.name = uj.name;
  switch (uj.type) {
    case urdf::Joint::REVOLUTE: joint.type = JointType::kRevolute; break;
    case urdf::Joint::CONTINUOUS: joint.type = JointType::kContinuous; break;
    case urdf::Joint::PRISMATIC: joint.type = JointType::kPrismatic; break;
    default:
      throw UrdfError(at() + ": joint '" + uj.name + "': type '" + joint_type_name(uj.type) +
                      "' is not supported on the chain " + base_link + " -> " + tip_link +
                      " (supported: revolute, continuous, prismatic, fixed)");
  }
  const Eigen::Vector3d axis(uj.axis.x, uj.axis.y, uj.axis.z);
  // urdfdom 3 keeps the axis as written: it neither normalises nor rejects a zero axis,
  // and an <axis/> without xyz reads as (0, 0, 0). So the check is here.
  if (!axis.allFinite() || axis.norm() < 1e-9) {
    std::ostringstream text;
    text << at() << ": joint '" << uj.name << "': <axis xyz=\"" << axis.x() << " " << axis.y() << " " << axis.z()
         << "\"> has zero length (an <axis> without xyz reads as zero too); "
         << "a moving joint needs a non-zero axis";
    throw UrdfError(text.str());
  }
  joint.axis = axis.normalized();
  joint.X_parent_joint = X_parent_joint;
  if (uj.limits) {
    if (joint.type != JointType::kContinuous) {
      joint.lower = uj.limits->lower;
      joint.upper = uj.limits->upper;
      if (!(joint.lower <= joint.upper))
        throw UrdfError(at() + ": joint '" + uj.name + "': <limit lower=" + std::to_string(joint.lower) +
                        " upper=" + std::to_string(joint.upper) + ">: lower must not exceed upper");
    }
    // URDF requires velocity and effort; 0 is read as "not given" (unlimited), since a
    // zero limit would lock the joint, which no robot description means.
    if (uj.limits->velocity > 0.0) joint.velocity_limit = uj.limits->velocity;
    if (uj.limits->effort > 0.0) joint.effort_limit = uj.limits->effort;
  }
  return joint;
}

// The chain's joints into `model`, and which moving body (joint index, -1 = base) each
// link of the path belongs to.
std::map<std::string, int> add_chain_joints(const std::vector<urdf::JointConstSharedPtr>& path, const std::string& file,
                                            const std::string& xml, RobotModel& model) {
  const std::string& base_link = model.base_link;
  const std::string& tip_link = model.tip_link;
  std::map<std::string, int> path_body;
  path_body[base_link] = -1;
  Eigen::Isometry3d X_acc = Eigen::Isometry3d::Identity();  // fixed joints since the last moving one
  for (const urdf::JointConstSharedPtr& uj : path) {
    const Eigen::Isometry3d X_origin = to_isometry(uj->parent_to_joint_origin_transform);
    if (uj->type == urdf::Joint::FIXED) {
      X_acc = X_acc * X_origin;
      path_body[uj->child_link_name] = model.dof() - 1;
      continue;
    }
    model.joints.push_back(moving_joint(*uj, X_acc * X_origin, file, xml, base_link, tip_link));
    X_acc.setIdentity();
    path_body[uj->child_link_name] = model.dof() - 1;
  }
  model.X_last_tip = X_acc;
  return path_body;
}

// Mass: every link in the base's subtree joins the body of its nearest path ancestor.
// Branches off the chain (tool changers, sensors, fingers) are rigid at their zero
// position: their joints are not part of the model.
void merge_masses(const urdf::ModelInterface& urdf_model, const urdf::LinkConstSharedPtr& base,
                  const std::map<std::string, int>& path_body, const std::string& file, const std::string& xml,
                  RobotModel& model) {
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
    if (!std::isfinite(body.mass) || !body.com.allFinite() || !body.inertia.allFinite())
      throw UrdfError(where(file, xml, "link", item.link->name) + ": link '" + item.link->name +
                      "': the mass of the rigid body it belongs to is not finite after merging its <inertial>");
    for (const urdf::JointSharedPtr& child_joint : item.link->child_joints) {
      const urdf::LinkConstSharedPtr child = urdf_model.getLink(child_joint->child_link_name);
      const auto on_path = path_body.find(child->name);
      const bool moving_on_path = on_path != path_body.end() && child_joint->type != urdf::Joint::FIXED;
      if (moving_on_path)
        stack.push_back({child, on_path->second, Eigen::Isometry3d::Identity()});
      else
        stack.push_back(
            {child, item.body, item.X_body_link * to_isometry(child_joint->parent_to_joint_origin_transform)});
    }
  }
}

RobotModel build_model(const std::string& xml, const std::string& file, const std::string& base_link,
                       const std::string& tip_link, const UrdfOptions& options) {
  check_xml_depth(xml, file);
  std::string messages;
  const urdf::ModelInterfaceSharedPtr urdf_model = parse_collecting(xml, file, messages);
  if (!urdf_model)
    throw UrdfError(file + ": not a valid URDF document (urdfdom: " +
                    (messages.empty() ? std::string("no reason given") : messages) + ")");
  // urdfdom's links own their children (shared_ptr) and see their parent through a weak_ptr,
  // so a cycle of parent joints (rejected below) is a cycle of owners that is never freed
  // (LeakSanitizer reported it). Whatever leaves this function, the ownership is cut first.
  struct CutLinkOwnership {
    const urdf::ModelInterfaceSharedPtr& model;
    ~CutLinkOwnership() {
      for (auto& named_link : model->links_) named_link.second->child_links.clear();
    }
  } const cut_link_ownership{urdf_model};

  check_joints(*urdf_model, file, xml);
  // Warnings only once the whole file is accepted: a refused file reports its error alone.
  std::vector<std::string> warnings;
  UrdfOptions checking = options;
  checking.warnings = &warnings;
  for (const auto& [name, link] : urdf_model->links_) check_inertial(*link, file, xml, checking);

  const urdf::LinkConstSharedPtr base = urdf_model->getLink(base_link);
  if (!base) throw UrdfError(file + ": base link '" + base_link + "' not found (no <link name=\"" + base_link + "\">)");
  const urdf::LinkConstSharedPtr tip = urdf_model->getLink(tip_link);
  if (!tip) throw UrdfError(file + ": tip link '" + tip_link + "' not found (no <link name=\"" + tip_link + "\">)");

  const std::vector<urdf::JointConstSharedPtr> path = chain_path(*urdf_model, tip, file, xml, base_link, tip_link);
  RobotModel model;
  model.name = urdf_model->getName();
  model.base_link = base_link;
  model.tip_link = tip_link;
  model.source_file = file;
  const std::map<std::string, int> path_body = add_chain_joints(path, file, xml, model);
  merge_masses(*urdf_model, base, path_body, file, xml, model);
  if (options.warnings) options.warnings->insert(options.warnings->end(), warnings.begin(), warnings.end());
  return model;
}

}  // namespace

RobotModel load_urdf(const std::string& file, const std::string& base_link, const std::string& tip_link,
                     const UrdfOptions& options) {
  std::ifstream in(file);
  if (!in) throw UrdfError(file + ": cannot open the URDF file (does it exist and is it readable?)");
  std::ostringstream text;
  text << in.rdbuf();
  return build_model(text.str(), file, base_link, tip_link, options);
}

RobotModel load_urdf_string(const std::string& xml, const std::string& base_link, const std::string& tip_link,
                            const std::string& name_for_messages, const UrdfOptions& options) {
  return build_model(xml, name_for_messages, base_link, tip_link, options);
}

}  // namespace quatasc::robot
