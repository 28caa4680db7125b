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
/// Throws UrdfError for a missing file, malformed XML, a missing link, a path that is not
/// a serial chain, or a zero joint axis.
RobotModel load_urdf(const std::string& file, const std::string& base_link, const std::string& tip_link);
/// The same from a URDF held in a string (`name_for_messages` stands for the file name).
RobotModel load_urdf_string(const std::string& xml, const std::string& base_link,
                            const std::string& tip_link, const std::string& name_for_messages = "<string>");

}  // namespace quatasc::robot
