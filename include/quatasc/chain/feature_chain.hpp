#pragma once
/// \file
/// The iTaSC feature chain o1 → f1 → f2 → o2 (paper §2.1, §3.1) as a list of primitive
/// transformations, and the builder that makes one from plain data.
///
/// Frames. The chain starts in the object frame o1, which is fixed in the world W
/// (X_W_o1). Frame 0 is o1; primitive i maps frame i to frame i + 1; the last frame is o2.
/// The builder records which frames are the feature frames f1 and f2, so their poses are
/// available after every kinematics update.
///
/// Primitives (each either a feature coordinate or a constant):
///  - fixed: a constant pose X (never a coordinate);
///  - translation by s along a unit axis a (given in frame i): X = (I, s a)      [s in m];
///  - rotation by θ about a unit axis a through the origin of frame i           [θ in rad];
///  - QuaternionJoint: a general 3-D rotation about the origin of frame i, valued by a unit
///    quaternion Q (Hamilton); its velocity is the angular velocity ω in Q's local axes,
///    i.e. the axes of frame i + 1, so it adds three columns to J_f (eq. 3).
///
/// Modelling elements (what a user declares) compile to primitives. An Euler triple in
/// any of the 12 sequences compiles, in the quaternion representation, to ONE
/// QuaternionJoint (the Euler angles remain available as a read-out: decompose_euler of
/// Q), and in the Euler representation to three rotation primitives about the sequence's
/// axes (the baseline whose J_f loses rank at the sequence's singularity).
///
/// A chain may hold several quaternion transformations, but only one may carry feature
/// coordinates; the others are constant re-orientations (§3.1). Uncertainty coordinates
/// χu (constant values that an estimator would update) are not modelled separately: a
/// constant primitive's value can be changed at configuration time.
///
/// Velocity layout: the columns of J_f (n_f of them) follow the chain order; a scalar
/// feature primitive owns one column, the feature QuaternionJoint owns three (ωx, ωy, ωz
/// in its local axes). Position layout: FeatureCoordinates holds the scalar feature
/// values in chain order plus the feature quaternion.

#include <quatasc/geometry/conventions.hpp>
#include <quatasc/geometry/euler.hpp>

#include <array>
#include <string>
#include <string_view>
#include <vector>

namespace quatasc::chain {

/// Whether a primitive carries feature coordinates or is a constant of the model.
enum class Role {
  kFeature,   ///< part of χf: solved by loop closure, a column (or three) of J_f
  kConstant,  ///< a known constant (e.g. a re-orientation), no column in J_f
};

/// How an Euler triple declared by the user is run.
enum class Representation {
  kQuaternion,  ///< as one QuaternionJoint (singularity free; the paper's method)
  kEuler,       ///< as three rotation coordinates (the baseline of the benchmarks)
};

/// The kinds of primitive transformation: what the user declares (an element) and what a
/// compiled chain holds (a Primitive). One element compiles to one primitive of its kind,
/// except kEuler: a declared Euler triple compiles to one kQuaternion primitive, or to three
/// kRotation primitives in the Euler representation, so a compiled chain never holds kEuler.
enum class ElementKind {
  kFixed,        ///< constant pose
  kTranslation,  ///< translation along a unit axis of the frame before it
  kRotation,     ///< rotation about a unit axis through the origin of the frame before it
  kQuaternion,   ///< general rotation valued by a unit quaternion (eq. 3)
  kEuler,        ///< declared only: an Euler triple (compiled as above)
};

const char* to_string(Representation representation);
const char* to_string(ElementKind kind);

/// One primitive transformation of the compiled chain.
struct Primitive {
  ElementKind type = ElementKind::kFixed;  ///< never kEuler (see ElementKind)
  Role role = Role::kConstant;
  /// Unique in the chain: the element's name, or an Euler angle's name.
  std::string name;
  /// kFixed: the constant pose of frame i + 1 in frame i.
  Eigen::Isometry3d X_fixed = Eigen::Isometry3d::Identity();
  /// kTranslation / kRotation: unit axis expressed in frame i (= frame i + 1).
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  /// kTranslation / kRotation: the constant value (kConstant) or the initial value of the
  /// coordinate (kFeature) [m or rad].
  double value = 0.0;
  /// kQuaternion: the constant value (kConstant) or the initial value (kFeature).
  Eigen::Quaterniond Q_value = Eigen::Quaterniond::Identity();
  /// kFeature scalar primitives: index into FeatureCoordinates::scalars; else −1.
  int scalar_index = -1;
  /// kFeature primitives: first column in J_f (three columns for kQuaternion); else −1.
  int velocity_index = -1;
  /// The element this primitive was compiled from.
  int element = -1;
};

/// One modelling element as declared, with the primitives it compiled to.
struct Element {
  ElementKind kind = ElementKind::kFixed;
  Role role = Role::kConstant;
  std::string name;
  /// kEuler: the sequence and the declared (initial or constant) angles [rad].
  geometry::EulerSequence sequence = geometry::EulerSequence::ZYZ;
  Eigen::Vector3d euler_angles = Eigen::Vector3d::Zero();
  /// kEuler: names of the three angles (the rotation coordinates of the Euler
  /// representation, e.g. "phi", "theta", "psi").
  std::array<std::string, 3> angle_names;
  /// Compiled primitives [first_primitive, first_primitive + num_primitives).
  int first_primitive = 0;
  int num_primitives = 0;
  /// True for a QuaternionJoint or Euler triple that carries feature coordinates: an
  /// "orientation element" whose angular velocity outputs can be defined (eq. 10).
  bool is_feature_orientation() const {
    return role == Role::kFeature && (kind == ElementKind::kQuaternion || kind == ElementKind::kEuler);
  }
};

/// The values of the feature coordinates χf (position level).
struct FeatureCoordinates {
  /// Scalar feature coordinates in chain order [m or rad] (FeatureChain::num_scalars()).
  Eigen::VectorXd scalars;
  /// The feature quaternion (identity if the chain has none); Hamilton, unit.
  Eigen::Quaterniond Q = Eigen::Quaterniond::Identity();
};

class ChainBuilder;

/// A compiled feature chain: constant after ChainBuilder::build (the "Model" of the
/// Model/Data split; ChainData in kinematics.hpp is its workspace).
class FeatureChain {
 public:
  Representation representation() const { return representation_; }
  const std::vector<Primitive>& primitives() const { return primitives_; }
  const std::vector<Element>& elements() const { return elements_; }
  int num_primitives() const { return static_cast<int>(primitives_.size()); }
  /// Number of frames, o1 (index 0) to o2 (index num_primitives()).
  int num_frames() const { return num_primitives() + 1; }
  /// n_f: number of columns of J_f (velocity-level feature coordinates).
  int num_velocities() const { return num_velocities_; }
  /// Number of scalar feature coordinates (FeatureCoordinates::scalars).
  int num_scalars() const { return num_scalars_; }
  /// Primitive index of the feature QuaternionJoint, or −1 if the chain has none.
  int feature_quaternion() const { return feature_quaternion_; }
  bool has_feature_quaternion() const { return feature_quaternion_ >= 0; }
  /// Frame indices of f1 and f2 (0 = o1, num_primitives() = o2).
  int frame_f1() const { return frame_f1_; }
  int frame_f2() const { return frame_f2_; }
  /// Pose of o1 in the world [m].
  const Eigen::Isometry3d& X_W_o1() const { return X_W_o1_; }

  /// Moves o1 (configuration time). Throws std::invalid_argument if X is not rigid.
  void set_X_W_o1(const Eigen::Isometry3d& X_W_o1);
  /// Changes the value of a constant scalar primitive (translation/rotation) or of a
  /// constant quaternion / Euler element (configuration time; e.g. an updated estimate
  /// of an uncertain re-orientation). Throws std::invalid_argument for an unknown name, a
  /// feature primitive, or a non-unit quaternion.
  void set_constant_value(std::string_view name, double value);
  void set_constant_rotation(std::string_view name, const Eigen::Quaterniond& Q);

  /// The declared initial values of the feature coordinates.
  FeatureCoordinates initial_coordinates() const;

  /// Element index by name, or −1.
  int find_element(std::string_view name) const;
  /// Element index by name; throws std::invalid_argument listing the element names.
  int element_index(std::string_view name) const;
  /// Index into FeatureCoordinates::scalars of a scalar feature coordinate, or −1.
  int find_scalar(std::string_view name) const;
  /// The same; throws std::invalid_argument listing the scalar coordinate names.
  int scalar_index(std::string_view name) const;
  /// Primitive index of a scalar feature coordinate (by its scalar index).
  int scalar_primitive(int scalar_index) const { return scalar_primitives_[scalar_index]; }
  /// Names of the scalar feature coordinates, in order.
  std::vector<std::string> scalar_names() const;
  /// Names of the J_f columns: scalar names, and "<Q>.wx", "<Q>.wy", "<Q>.wz".
  std::vector<std::string> velocity_names() const;
  /// First and one-past-last frame of an element (the frames before and after it).
  int element_frame_before(int element) const { return elements_[element].first_primitive; }
  int element_frame_after(int element) const {
    return elements_[element].first_primitive + elements_[element].num_primitives;
  }

 private:
  friend class ChainBuilder;
  Representation representation_ = Representation::kQuaternion;
  std::vector<Primitive> primitives_;
  std::vector<Element> elements_;
  std::vector<int> scalar_primitives_;
  int num_velocities_ = 0;
  int num_scalars_ = 0;
  int feature_quaternion_ = -1;
  int frame_f1_ = -1;
  int frame_f2_ = -1;
  Eigen::Isometry3d X_W_o1_ = Eigen::Isometry3d::Identity();
};

/// Builds a FeatureChain from plain data, element by element, in chain order from o1 to
/// o2. Every method checks its input at once and throws std::invalid_argument whose
/// message names the element (index and name) and the field, e.g.
///   "feature chain element #3 'rz': rotation axis has zero length; expected a non-zero 3-vector".
/// A parser adds its file and line in front. Axes of non-zero length are normalized.
class ChainBuilder {
 public:
  ChainBuilder() = default;

  /// Pose of o1 in the world (default identity).
  ChainBuilder& world_to_o1(const Eigen::Isometry3d& X_W_o1);

  /// A fixed transformation: the pose of the next frame in the current one.
  ChainBuilder& fixed(std::string name, const Eigen::Isometry3d& X);
  /// The same from a translation [m] and a unit quaternion (w, x, y, z order in Eigen's
  /// constructor); throws for a non-unit quaternion (|‖Q‖ − 1| > 1e-6).
  ChainBuilder& fixed(std::string name, const Eigen::Vector3d& p, const Eigen::Quaterniond& R);
  /// Translation along `axis` (current frame). `value` is the initial (feature) or
  /// constant value [m].
  ChainBuilder& translation(std::string name, const Eigen::Vector3d& axis, Role role = Role::kFeature,
                            double value = 0.0);
  /// Rotation about `axis` through the current frame's origin; `value` [rad].
  ChainBuilder& rotation(std::string name, const Eigen::Vector3d& axis, Role role = Role::kFeature, double value = 0.0);
  /// A QuaternionJoint with initial (feature) or constant value Q (must be unit).
  ChainBuilder& quaternion(std::string name, Role role = Role::kFeature,
                           const Eigen::Quaterniond& Q = Eigen::Quaterniond::Identity());
  /// An Euler triple R = R_a0(angles[0]) R_a1(angles[1]) R_a2(angles[2]) (intrinsic,
  /// geometry/euler.hpp) with initial (feature) or constant angles [rad]. `angle_names`
  /// name the three rotation coordinates of the Euler representation; empty names
  /// default to "<name>.0", "<name>.1", "<name>.2".
  ChainBuilder& euler(std::string name, geometry::EulerSequence sequence, const Eigen::Vector3d& angles,
                      Role role = Role::kFeature, std::array<std::string, 3> angle_names = {});

  /// Marks the frame after the elements added so far as the feature frame f1 (resp. f2).
  /// f1 must be marked before f2, each once; f1 = f2 is allowed.
  ChainBuilder& frame_f1();
  ChainBuilder& frame_f2();

  /// Compiles the chain. Throws std::invalid_argument if f1 or f2 was not marked.
  FeatureChain build(Representation representation = Representation::kQuaternion) const;

 private:
  std::string describe(std::size_t index, const std::string& name) const;
  void check_name(const std::string& name, const std::array<std::string, 3>* extra) const;
  void add(Element element, const Primitive& prototype);
  std::vector<Element> elements_;
  std::vector<Primitive> prototypes_;  // one per element: axis / pose / value data
  std::vector<std::string> names_;     // every name taken (elements and Euler angles)
  int f1_after_ = -1;                  // number of elements before f1
  int f2_after_ = -1;
  bool has_feature_orientation_ = false;
  Eigen::Isometry3d X_W_o1_ = Eigen::Isometry3d::Identity();
};

}  // namespace quatasc::chain
