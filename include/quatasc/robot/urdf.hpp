#pragma once
/// \file
/// Loading a RobotModel from a URDF file with urdfdom (target quatasc::urdf).

#include <quatasc/robot/robot_model.hpp>

#include <stdexcept>
#include <string>
#include <vector>

namespace quatasc::robot {

/// Thrown for a file that cannot be used: the message names the file and the element.
class UrdfError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// How a URDF that is usable but not physically consistent is treated.
///
/// Published robot descriptions often carry link inertias whose principal moments break
/// the triangle inequality I_a + I_b ≥ I_c (no rigid body has them; e.g. a Panda link 6
/// with (0.00134, 0.00430, 0.00596) kg m²). Such a tensor is still symmetric positive
/// semi-definite, so kinematics and the joint-space inertia M(q) stay well defined: by
/// default the file loads and each such link gives one warning. A physics engine that
/// integrates the links' dynamics needs a physical body: it loads with `strict`.
/// What is truly broken is refused either way: a negative, NaN or infinite mass, a NaN or
/// infinite inertia entry, or an inertia with a negative principal moment.
struct UrdfOptions {
  /// Refuse (UrdfError) an inertia that breaks the triangle inequality, instead of warning.
  bool strict = false;
  /// If not null, receives one line per warning, in link-name order, e.g.
  /// `panda.urdf:88: link 'panda_link6': \<inertial\>: principal moments (…) kg m^2 break the
  /// triangle inequality …`. The library prints nothing: a program prints these if it wants.
  std::vector<std::string>* warnings = nullptr;
};

/// Loads the serial chain from `base_link` to `tip_link` of a URDF file. Revolute,
/// continuous, prismatic and fixed joints; limits and inertials are read.
///
/// Fixed joints on the chain are folded into the next moving joint's X_parent_joint (or
/// into X_last_tip after the last one). Every link below the base joins the body of its
/// nearest moving chain joint (the base body if none): links rigidly attached by fixed
/// joints, and branches off the chain (their joints frozen at zero). Inertials are merged
/// with the parallel-axis theorem. Joint axes are normalised. A velocity or effort limit
/// of 0 is read as "not given" (kNoLimit). Links above the base are ignored.
///
/// Throws UrdfError for a missing file, malformed XML or a document urdfdom rejects (with
/// urdfdom's reason), a missing link, a path that is not a serial chain (tip not below the
/// base), a zero joint axis, a planar or floating joint on the chain, lower > upper, or a
/// broken `<inertial>` (see UrdfOptions; with `strict`, also an unphysical inertia).
/// Messages start with `file:` or `file:line:` (the line of the joint element) and name
/// the element. urdfdom's console output is captured, not printed. Thread-safe.
RobotModel load_urdf(const std::string& file, const std::string& base_link, const std::string& tip_link,
                     const UrdfOptions& options = {});
/// The same from a URDF held in a string (`name_for_messages` stands for the file name).
RobotModel load_urdf_string(const std::string& xml, const std::string& base_link, const std::string& tip_link,
                            const std::string& name_for_messages = "<string>", const UrdfOptions& options = {});

}  // namespace quatasc::robot
