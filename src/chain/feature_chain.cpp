/// \file
/// FeatureChain accessors and the ChainBuilder (configuration time: may allocate, throws
/// std::invalid_argument on bad data).

#include <quatasc/chain/feature_chain.hpp>

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace quatasc::chain {

namespace {

constexpr double kUnitTolerance = 1e-6;  // |‖Q‖ − 1| and orthonormality of a rotation

std::string join(const std::vector<std::string>& names) {
  std::string out = "[";
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i > 0) out += ", ";
    out += names[i];
  }
  return out + "]";
}

std::string vector_text(const Eigen::Vector3d& v) {
  std::ostringstream s;
  s << "(" << v.x() << ", " << v.y() << ", " << v.z() << ")";
  return s.str();
}

bool is_finite(const Eigen::Isometry3d& X) { return X.matrix().allFinite(); }

bool is_rotation(const Eigen::Matrix3d& R) {
  return R.allFinite() && (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < kUnitTolerance &&
         R.determinant() > 0.0;
}

}  // namespace

const char* to_string(Representation representation) {
  switch (representation) {
    case Representation::kQuaternion: return "quaternion";
    case Representation::kEuler: return "euler";
  }
  return "?";
}

const char* to_string(ElementKind kind) {
  switch (kind) {
    case ElementKind::kFixed: return "fixed";
    case ElementKind::kTranslation: return "translation";
    case ElementKind::kRotation: return "rotation";
    case ElementKind::kQuaternion: return "quaternion";
    case ElementKind::kEuler: return "euler";
  }
  return "?";
}

// ---------------------------------------------------------------------------------------
// FeatureChain

void FeatureChain::set_X_W_o1(const Eigen::Isometry3d& X_W_o1) {
  if (!is_finite(X_W_o1) || !is_rotation(X_W_o1.linear())) {
    throw std::invalid_argument("feature chain: X_W_o1 is not a finite rigid transformation");
  }
  X_W_o1_ = X_W_o1;
}

void FeatureChain::set_constant_value(std::string_view name, double value) {
  for (Primitive& p : primitives_) {
    if (p.name != name) continue;
    if (p.role != Role::kConstant || (p.type != ElementKind::kTranslation && p.type != ElementKind::kRotation)) {
      throw std::invalid_argument("feature chain: '" + std::string(name) +
                                  "' is not a constant translation or rotation");
    }
    if (!std::isfinite(value)) {
      throw std::invalid_argument("feature chain: value of '" + std::string(name) + "' is not finite");
    }
    p.value = value;
    return;
  }
  throw std::invalid_argument("feature chain: no primitive named '" + std::string(name) + "'");
}

void FeatureChain::set_constant_rotation(std::string_view name, const Eigen::Quaterniond& Q) {
  for (Primitive& p : primitives_) {
    if (p.name != name) continue;
    if (p.role != Role::kConstant || p.type != ElementKind::kQuaternion) {
      throw std::invalid_argument("feature chain: '" + std::string(name) + "' is not a constant quaternion");
    }
    if (!Q.coeffs().allFinite() || std::abs(Q.norm() - 1.0) > kUnitTolerance) {
      throw std::invalid_argument("feature chain: quaternion for '" + std::string(name) + "' is not unit");
    }
    p.Q_value = Q.normalized();
    return;
  }
  throw std::invalid_argument("feature chain: no primitive named '" + std::string(name) + "'");
}

FeatureCoordinates FeatureChain::initial_coordinates() const {
  FeatureCoordinates chi;
  chi.scalars.resize(num_scalars_);
  for (const Primitive& p : primitives_) {
    if (p.scalar_index >= 0) chi.scalars[p.scalar_index] = p.value;
  }
  if (feature_quaternion_ >= 0) chi.Q = primitives_[feature_quaternion_].Q_value;
  return chi;
}

int FeatureChain::find_element(std::string_view name) const {
  for (std::size_t i = 0; i < elements_.size(); ++i) {
    if (elements_[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

int FeatureChain::element_index(std::string_view name) const {
  const int i = find_element(name);
  if (i < 0) {
    std::vector<std::string> names;
    for (const Element& e : elements_) names.push_back(e.name);
    throw std::invalid_argument("feature chain: unknown element '" + std::string(name) + "'; elements are " +
                                join(names));
  }
  return i;
}

int FeatureChain::find_scalar(std::string_view name) const {
  for (int s = 0; s < num_scalars_; ++s) {
    if (primitives_[scalar_primitives_[s]].name == name) return s;
  }
  return -1;
}

int FeatureChain::scalar_index(std::string_view name) const {
  const int s = find_scalar(name);
  if (s < 0) {
    throw std::invalid_argument("feature chain: unknown feature coordinate '" + std::string(name) +
                                "'; scalar feature coordinates are " + join(scalar_names()) + " (" +
                                to_string(representation_) + " representation)");
  }
  return s;
}

std::vector<std::string> FeatureChain::scalar_names() const {
  std::vector<std::string> names;
  for (int s = 0; s < num_scalars_; ++s) names.push_back(primitives_[scalar_primitives_[s]].name);
  return names;
}

std::vector<std::string> FeatureChain::velocity_names() const {
  std::vector<std::string> names;
  for (const Primitive& p : primitives_) {
    if (p.role != Role::kFeature) continue;
    if (p.type == ElementKind::kQuaternion) {
      for (const char* axis : {".wx", ".wy", ".wz"}) names.push_back(p.name + axis);
    } else {
      names.push_back(p.name);
    }
  }
  return names;
}

// ---------------------------------------------------------------------------------------
// ChainBuilder

std::string ChainBuilder::describe(std::size_t index, const std::string& name) const {
  return "feature chain element #" + std::to_string(index) + " '" + name + "'";
}

void ChainBuilder::check_name(const std::string& name, const std::array<std::string, 3>* extra) const {
  const std::string what = describe(elements_.size(), name);
  if (name.empty()) throw std::invalid_argument(what + ": name is empty");
  std::vector<std::string> taken = names_;
  auto take = [&](const std::string& n) {
    for (const std::string& t : taken) {
      if (t == n) throw std::invalid_argument(what + ": name '" + n + "' is already used");
    }
    taken.push_back(n);
  };
  take(name);
  if (extra != nullptr) {
    for (const std::string& n : *extra) take(n);
  }
}

void ChainBuilder::add(Element element, const Primitive& prototype) {
  names_.push_back(element.name);
  if (element.kind == ElementKind::kEuler) {
    for (const std::string& n : element.angle_names) names_.push_back(n);
  }
  elements_.push_back(std::move(element));
  prototypes_.push_back(prototype);
}

ChainBuilder& ChainBuilder::world_to_o1(const Eigen::Isometry3d& X_W_o1) {
  if (!is_finite(X_W_o1) || !is_rotation(X_W_o1.linear())) {
    throw std::invalid_argument("feature chain: X_W_o1: linear part is not a rotation (or not finite)");
  }
  X_W_o1_ = X_W_o1;
  return *this;
}

ChainBuilder& ChainBuilder::fixed(std::string name, const Eigen::Isometry3d& X) {
  check_name(name, nullptr);
  const std::string what = describe(elements_.size(), name);
  if (!is_finite(X)) throw std::invalid_argument(what + ": pose is not finite");
  if (!is_rotation(X.linear())) {
    throw std::invalid_argument(what + ": rotation part is not a rotation matrix (orthonormal, det +1)");
  }
  Element e;
  e.kind = ElementKind::kFixed;
  e.name = std::move(name);
  Primitive p;
  p.type = ElementKind::kFixed;
  p.X_fixed = X;
  add(std::move(e), p);
  return *this;
}

ChainBuilder& ChainBuilder::fixed(std::string name, const Eigen::Vector3d& p, const Eigen::Quaterniond& R) {
  const std::string what = describe(elements_.size(), name);
  if (!p.allFinite()) throw std::invalid_argument(what + ": translation is not finite");
  if (!R.coeffs().allFinite() || std::abs(R.norm() - 1.0) > kUnitTolerance) {
    throw std::invalid_argument(what + ": rotation quaternion is not unit (norm " + std::to_string(R.norm()) +
                                "); expected ‖Q‖ = 1");
  }
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = R.normalized().toRotationMatrix();
  X.translation() = p;
  return fixed(std::move(name), X);
}

namespace {
Eigen::Vector3d checked_axis(const std::string& what, const char* kind, const Eigen::Vector3d& axis) {
  if (!axis.allFinite() || axis.norm() < 1e-9) {
    throw std::invalid_argument(what + ": " + kind + " axis " + vector_text(axis) +
                                " has zero length; expected a non-zero 3-vector");
  }
  return axis.normalized();
}
}  // namespace

ChainBuilder& ChainBuilder::translation(std::string name, const Eigen::Vector3d& axis, Role role, double value) {
  check_name(name, nullptr);
  const std::string what = describe(elements_.size(), name);
  Primitive p;
  p.type = ElementKind::kTranslation;
  p.axis = checked_axis(what, "translation", axis);
  if (!std::isfinite(value)) throw std::invalid_argument(what + ": value is not finite");
  p.value = value;
  p.role = role;
  Element e;
  e.kind = ElementKind::kTranslation;
  e.role = role;
  e.name = std::move(name);
  add(std::move(e), p);
  return *this;
}

ChainBuilder& ChainBuilder::rotation(std::string name, const Eigen::Vector3d& axis, Role role, double value) {
  check_name(name, nullptr);
  const std::string what = describe(elements_.size(), name);
  Primitive p;
  p.type = ElementKind::kRotation;
  p.axis = checked_axis(what, "rotation", axis);
  if (!std::isfinite(value)) throw std::invalid_argument(what + ": value is not finite");
  p.value = value;
  p.role = role;
  Element e;
  e.kind = ElementKind::kRotation;
  e.role = role;
  e.name = std::move(name);
  add(std::move(e), p);
  return *this;
}

ChainBuilder& ChainBuilder::quaternion(std::string name, Role role, const Eigen::Quaterniond& Q) {
  check_name(name, nullptr);
  const std::string what = describe(elements_.size(), name);
  if (!Q.coeffs().allFinite() || std::abs(Q.norm() - 1.0) > kUnitTolerance) {
    throw std::invalid_argument(what + ": quaternion (w, x, y, z) = (" + std::to_string(Q.w()) + ", " +
                                std::to_string(Q.x()) + ", " + std::to_string(Q.y()) + ", " + std::to_string(Q.z()) +
                                ") is not unit; expected ‖Q‖ = 1");
  }
  if (role == Role::kFeature && has_feature_orientation_) {
    throw std::invalid_argument(what +
                                ": a second feature quaternion; only one quaternion transformation may carry "
                                "feature coordinates (paper §3.1), make the others constant");
  }
  Primitive p;
  p.type = ElementKind::kQuaternion;
  p.Q_value = Q.normalized();
  p.role = role;
  Element e;
  e.kind = ElementKind::kQuaternion;
  e.role = role;
  e.name = std::move(name);
  if (role == Role::kFeature) has_feature_orientation_ = true;
  add(std::move(e), p);
  return *this;
}

ChainBuilder& ChainBuilder::euler(std::string name, geometry::EulerSequence sequence, const Eigen::Vector3d& angles,
                                  Role role, std::array<std::string, 3> angle_names) {
  for (int k = 0; k < 3; ++k) {
    if (angle_names[k].empty()) angle_names[k] = name + "." + std::to_string(k);
  }
  check_name(name, &angle_names);
  const std::string what = describe(elements_.size(), name);
  if (!angles.allFinite()) throw std::invalid_argument(what + ": Euler angles are not finite");
  if (role == Role::kFeature && has_feature_orientation_) {
    throw std::invalid_argument(what +
                                ": a second feature quaternion (an Euler triple compiles to one); only one "
                                "quaternion transformation may carry feature coordinates (paper §3.1)");
  }
  Primitive p;
  p.type = ElementKind::kQuaternion;
  p.Q_value = geometry::euler_to_quaternion(sequence, angles);
  p.role = role;
  Element e;
  e.kind = ElementKind::kEuler;
  e.role = role;
  e.name = std::move(name);
  e.sequence = sequence;
  e.euler_angles = angles;
  e.angle_names = std::move(angle_names);
  if (role == Role::kFeature) has_feature_orientation_ = true;
  add(std::move(e), p);
  return *this;
}

ChainBuilder& ChainBuilder::frame_f1() {
  if (f1_after_ >= 0) throw std::invalid_argument("feature chain: frame f1 is marked twice");
  if (f2_after_ >= 0) throw std::invalid_argument("feature chain: frame f1 must be marked before f2");
  f1_after_ = static_cast<int>(elements_.size());
  return *this;
}

ChainBuilder& ChainBuilder::frame_f2() {
  if (f2_after_ >= 0) throw std::invalid_argument("feature chain: frame f2 is marked twice");
  if (f1_after_ < 0) throw std::invalid_argument("feature chain: frame f2 marked before f1");
  f2_after_ = static_cast<int>(elements_.size());
  return *this;
}

FeatureChain ChainBuilder::build(Representation representation) const {
  if (f1_after_ < 0) throw std::invalid_argument("feature chain: frame f1 is not marked (call frame_f1())");
  if (f2_after_ < 0) throw std::invalid_argument("feature chain: frame f2 is not marked (call frame_f2())");
  FeatureChain chain;
  chain.representation_ = representation;
  chain.X_W_o1_ = X_W_o1_;
  for (std::size_t i = 0; i < elements_.size(); ++i) {
    if (static_cast<int>(i) == f1_after_) chain.frame_f1_ = chain.num_primitives();
    if (static_cast<int>(i) == f2_after_) chain.frame_f2_ = chain.num_primitives();
    Element e = elements_[i];
    e.first_primitive = chain.num_primitives();
    const Primitive& proto = prototypes_[i];
    auto push = [&](Primitive p) {
      p.element = static_cast<int>(i);
      if (p.role == Role::kFeature) {
        p.velocity_index = chain.num_velocities_;
        if (p.type == ElementKind::kQuaternion) {
          chain.feature_quaternion_ = chain.num_primitives();
          chain.num_velocities_ += 3;
        } else {
          p.scalar_index = chain.num_scalars_++;
          chain.scalar_primitives_.push_back(chain.num_primitives());
          chain.num_velocities_ += 1;
        }
      }
      chain.primitives_.push_back(std::move(p));
    };
    if (e.kind == ElementKind::kEuler && e.role == Role::kFeature && representation == Representation::kEuler) {
      const std::array<int, 3> axes = geometry::euler_axes(e.sequence);
      for (int k = 0; k < 3; ++k) {
        Primitive p;
        p.type = ElementKind::kRotation;
        p.role = Role::kFeature;
        p.name = e.angle_names[k];
        p.axis = Eigen::Vector3d::Unit(axes[k]);
        p.value = e.euler_angles[k];
        push(std::move(p));
      }
    } else {
      Primitive p = proto;
      p.name = e.name;
      push(std::move(p));
    }
    e.num_primitives = chain.num_primitives() - e.first_primitive;
    chain.elements_.push_back(std::move(e));
  }
  if (f1_after_ == static_cast<int>(elements_.size())) chain.frame_f1_ = chain.num_primitives();
  if (f2_after_ == static_cast<int>(elements_.size())) chain.frame_f2_ = chain.num_primitives();
  return chain;
}

}  // namespace quatasc::chain
