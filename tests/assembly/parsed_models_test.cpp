// The robot's URDF and the scene file parsed once per process and text
// (src/assembly/parsed_models.hpp): what a fresh load gives, warnings included; an edited
// file is parsed again; a file that cannot be read or parsed gets the loader's own message,
// every time.

#include "assembly/parsed_models.hpp"

#include <quatasc/robot/urdf.hpp>
#include <quatasc/sim/scene_config.hpp>

#include <gtest/gtest.h>

#include "support/run_files.hpp"

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

namespace quatasc::assembly::detail {
namespace {

namespace fs = std::filesystem;
using quatasc::test::read_text;

std::string replaced(std::string text, const std::string& what, const std::string& by) {
  const std::size_t at = text.find(what);
  EXPECT_NE(at, std::string::npos) << what;
  return at == std::string::npos ? text : text.replace(at, what.size(), by);
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "no error";
}

// The test's own fresh folder in the build tree (test_runs/parsed_models_<test>), with
// copies of the files it edits.
struct Folder {
  fs::path dir = quatasc::test::fresh_run_dir(std::string("parsed_models_") +
                                              ::testing::UnitTest::GetInstance()->current_test_info()->name());
  std::string write(const std::string& name, const std::string& text) const {
    const std::string path = (dir / name).string();
    std::ofstream(path, std::ios::binary) << text;
    return path;
  }
};

const std::string kData = QUATASC_TEST_DATA_DIR;
const std::string kIrb140 = kData + "/robots/irb140.urdf";
const std::string kScene = kData + "/scenes/estop.yaml";
const std::string kRobotTestData = QUATASC_ROBOT_TEST_DATA_DIR;

TEST(ParsedModels, TheUrdfIsAFreshLoadsWithItsWarningsAndAnEditedFileIsParsedAgain) {
  const Folder folder;
  const std::string path = folder.write("robot.urdf", read_text(kIrb140));
  const robot::RobotModel fresh = robot::load_urdf(path, "base_link", "tool0");
  const ParsedUrdf first = parsed_urdf(path, "base_link", "tool0"), again = parsed_urdf(path, "base_link", "tool0");
  ASSERT_EQ(first.model.dof(), fresh.dof());
  for (int j = 0; j < fresh.dof(); ++j) {
    const auto J = static_cast<std::size_t>(j);
    EXPECT_EQ(first.model.joints[J].name, fresh.joints[J].name);
    EXPECT_EQ(first.model.joints[J].upper, fresh.joints[J].upper);
    EXPECT_EQ(again.model.joints[J].velocity_limit, fresh.joints[J].velocity_limit);
    EXPECT_EQ(again.model.joints[J].body.mass, fresh.joints[J].body.mass);
  }
  EXPECT_TRUE(first.warnings.empty());
  // Another tip is its own entry.
  EXPECT_EQ(parsed_urdf(path, "base_link", "link_3").model.dof(), 3);

  // Edited between two runs: the first joint's upper limit changed.
  folder.write("robot.urdf", replaced(read_text(path), "upper=\"3.141592653589793\"", "upper=\"1.5\""));
  EXPECT_EQ(parsed_urdf(path, "base_link", "tool0").model.joints[0].upper, 1.5);
  EXPECT_EQ(parsed_urdf(path, "base_link", "tool0").model.joints[0].upper, 1.5);
}

// A URDF that loads with a warning (an inertia no rigid body has) gives it on every call.
TEST(ParsedModels, AUrdfsWarningsComeWithItEveryTime) {
  const std::string path = kRobotTestData + "/panda_link6_inertia.urdf";
  std::vector<std::string> theirs;
  robot::UrdfOptions options;
  options.warnings = &theirs;
  robot::load_urdf(path, "panda_link0", "panda_link8", options);
  ASSERT_EQ(theirs.size(), 1u);
  for (int k = 0; k < 2; ++k) EXPECT_EQ(parsed_urdf(path, "panda_link0", "panda_link8").warnings, theirs);
}

TEST(ParsedModels, AUrdfThatCannotBeLoadedGetsLoadUrdfsMessageEveryTime) {
  const Folder folder;
  const std::string missing = (folder.dir / "none.urdf").string();
  const std::string broken = folder.write("broken.urdf", replaced(read_text(kIrb140), "</robot>", ""));
  for (const std::string& path : {missing, folder.dir.string(), broken}) {
    const std::string theirs = message_of([&] { robot::load_urdf(path, "base_link", "tool0"); });
    ASSERT_NE(theirs, "no error") << path;
    for (int k = 0; k < 2; ++k) EXPECT_EQ(message_of([&] { parsed_urdf(path, "base_link", "tool0"); }), theirs);
  }
  // A good file asked for a link it does not have.
  const std::string theirs = message_of([&] { robot::load_urdf(kIrb140, "base_link", "no_such_link"); });
  EXPECT_NE(theirs.find("no_such_link"), std::string::npos) << theirs;
  EXPECT_EQ(message_of([&] { parsed_urdf(kIrb140, "base_link", "no_such_link"); }), theirs);
}

TEST(ParsedModels, TheSceneIsAFreshLoadsAndAnEditedFileIsParsedAgain) {
  const Folder folder;
  const std::string path = folder.write("scene.yaml", read_text(kScene));
  const sim::SceneConfig fresh = sim::load_scene(path);
  const sim::SceneConfig first = parsed_scene(path), again = parsed_scene(path);
  EXPECT_EQ(first.source_file, path);
  EXPECT_EQ(first.casing.hole_diameter, fresh.casing.hole_diameter);
  EXPECT_EQ(again.sensor.linear_stiffness, fresh.sensor.linear_stiffness);
  EXPECT_EQ(again.simulation.solver_iterations, fresh.simulation.solver_iterations);
  EXPECT_TRUE(again.X_W_B.isApprox(fresh.X_W_B, 0.0));

  folder.write("scene.yaml", replaced(read_text(path), "hole_diameter_m: 0.0223", "hole_diameter_m: 0.0224"));
  EXPECT_EQ(parsed_scene(path).casing.hole_diameter, 0.0224);
  EXPECT_EQ(parsed_scene(path).casing.hole_diameter, 0.0224);
}

TEST(ParsedModels, ASceneThatCannotBeLoadedGetsLoadScenesMessageEveryTime) {
  const Folder folder;
  const std::string missing = (folder.dir / "none.yaml").string();
  const std::string bad_value =
      folder.write("bad.yaml", replaced(read_text(kScene), "hole_diameter_m: 0.0223", "hole_diameter_m: -1"));
  const std::string bad_yaml = folder.write("syntax.yaml", read_text(kScene) + "\n  : [\n");
  const std::string folder_path = folder.dir.string();
  for (const std::string& path : {missing, folder_path, bad_value, bad_yaml}) {
    const std::string theirs = message_of([&] { sim::load_scene(path); });
    ASSERT_NE(theirs, "no error") << path;
    EXPECT_EQ(theirs.rfind(path + ":", 0), 0u) << theirs;  // the message names the file first
    for (int k = 0; k < 2; ++k) EXPECT_EQ(message_of([&] { parsed_scene(path); }), theirs);
  }
  EXPECT_NE(message_of([&] { sim::load_scene(missing); }).find("cannot open the scene file"), std::string::npos);
  EXPECT_NE(message_of([&] { sim::load_scene(folder_path); }).find("cannot open the scene file"), std::string::npos);
  EXPECT_NE(message_of([&] { sim::load_scene(bad_value); }).find("hole_diameter"), std::string::npos);
  EXPECT_NE(message_of([&] { sim::load_scene(bad_yaml); }).find("YAML syntax error"), std::string::npos);
}

// load_scene_string names what it was given to stand for the file.
TEST(ParsedModels, ASceneFromTextNamesWhatItStandsFor) {
  const sim::SceneConfig scene = sim::load_scene_string(read_text(kScene), "my-scene");
  EXPECT_EQ(scene.source_file, "my-scene");
  EXPECT_EQ(scene.casing.hole_diameter, sim::load_scene(kScene).casing.hole_diameter);
  const std::string m = message_of(
      [] { sim::load_scene_string(replaced(read_text(kScene), "hole_diameter_m: 0.0223", "hole_diameter_m: -1")); });
  EXPECT_EQ(m.rfind("<string>:", 0), 0u) << m;
}

}  // namespace
}  // namespace quatasc::assembly::detail
