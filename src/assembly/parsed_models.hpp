#pragma once
// Internal: the robot's URDF and the scene file, parsed once per process and text (what a
// sweep's runs share, as they share the task file: parsed_tasks.hpp).

#include <quatasc/robot/robot_model.hpp>
#include <quatasc/sim/scene_config.hpp>

#include <string>
#include <vector>

namespace quatasc::assembly::detail {

/// A URDF's chain from base_link to tip_link and the warnings its load gave.
struct ParsedUrdf {
  robot::RobotModel model;
  std::vector<std::string> warnings;
};

/// The URDF at `path` as robot::load_urdf() loads it (default options, the warnings
/// collected): the same model, the same UrdfError. The file is read each time and the last
/// few parses are kept by path, text and links, so an edited file is parsed again.
ParsedUrdf parsed_urdf(const std::string& path, const std::string& base_link, const std::string& tip_link);

/// The scene file at `path` as sim::load_scene() loads it: the same SceneConfig, the same
/// error. Kept by path and text as parsed_urdf() keeps URDFs.
sim::SceneConfig parsed_scene(const std::string& path);

}  // namespace quatasc::assembly::detail
