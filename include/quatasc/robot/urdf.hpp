#pragma once
/// \file
/// Loading a RobotModel from a URDF file with urdfdom (target quatasc::urdf).

#include <quatasc/robot/robot_model.hpp>

#include <stdexcept>
#include <string>

namespace quatasc::robot {

/// Thrown for a file that cannot be used: the message names the file and the element.
class UrdfError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Loads the serial chain from `base_link` to `tip_link` of a URDF file. Revolute,
/// continuous, prismatic and fixed joints; limits and inertials are read.
///
/// Fixed joints on the chain are folded into the next moving joint's X_parent_joint (or
/// into X_last_tip after the last one). Every link below the base joins the body of its
/// nearest moving chain joint (the base body if none): links rigidly attached by fixed
/// joints, and branches off the chain (their joints frozen at zero). Inertials are merged
/// with the parallel-axis theorem. Joint axes are normalised. A velocity or effort limit
/// of 0 is read as "not given" (1e300). Links above the base are ignored.
///
/// Throws UrdfError for a missing file, malformed XML or a document urdfdom rejects (with
/// urdfdom's reason), a missing link, a path that is not a serial chain (tip not below the
/// base), a zero joint axis, a planar or floating joint on the chain, or lower > upper.
/// Messages start with `file:` or `file:line:` (the line of the joint element) and name
/// the element. urdfdom's console output is captured, not printed. Thread-safe.
RobotModel load_urdf(const std::string& file, const std::string& base_link, const std::string& tip_link);
/// The same from a URDF held in a string (`name_for_messages` stands for the file name).
RobotModel load_urdf_string(const std::string& xml, const std::string& base_link,
                            const std::string& tip_link, const std::string& name_for_messages = "<string>");

}  // namespace quatasc::robot
