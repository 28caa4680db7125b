// Text conventions the hostile corpus does not reject: a UTF-8 byte-order mark and CRLF
// line endings are what a Windows editor writes. Decision (documented in `docs/testing.md#bad-input`): every reader accepts both, and a file with them means exactly what
// it means without them. Each test parses the repo's valid file three ways and compares.

#include <quatasc/assembly/task_file.hpp>
#include <quatasc/qp/qp_file.hpp>
#include <quatasc/robot/urdf.hpp>
#include <quatasc/sim/scene_config.hpp>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;

const std::string kData = QUATASC_TEST_DATA_DIR;
const std::string kBom = "\xEF\xBB\xBF";

std::string read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string crlf(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '\n') out += '\r';
    out += c;
  }
  return out;
}

// Written into the build tree: load_scene and load_task_file read files.
std::string write_temp(const std::string& name, const std::string& text) {
  const fs::path dir = fs::path(QUATASC_BINARY_DIR) / "tests" / "hostile" / "text_conventions";
  fs::create_directories(dir);
  const fs::path p = dir / name;
  std::ofstream(p, std::ios::binary) << text;
  return p.string();
}

TEST(TextConventions, QpFileWithCrlfAndBom) {
  const std::string text = read(kData + "/reference/maros_meszaros/HS21.qp");
  ASSERT_FALSE(text.empty());
  std::istringstream plain_in(text), crlf_in(crlf(text)), bom_in(kBom + text);
  const quatasc::qp::QpFile plain = quatasc::qp::parse_qp(plain_in, "HS21.qp");
  const quatasc::qp::QpFile with_crlf = quatasc::qp::parse_qp(crlf_in, "HS21_crlf.qp");
  EXPECT_EQ(with_crlf.name, plain.name);
  EXPECT_EQ(with_crlf.P, plain.P);
  EXPECT_EQ(with_crlf.u, plain.u);
  EXPECT_EQ(with_crlf.objective, plain.objective);
  const quatasc::qp::QpFile with_bom = quatasc::qp::parse_qp(bom_in, "HS21_bom.qp");
  EXPECT_EQ(with_bom.name, plain.name);
  EXPECT_EQ(with_bom.A, plain.A);
  EXPECT_EQ(with_bom.objective, -99.96);
}

TEST(TextConventions, TaskFileWithCrlfAndBom) {
  const std::string path = kData + "/tasks/estop_insertion.yaml";
  const std::string text = read(path);
  const std::string base = kData + "/tasks";
  using quatasc::assembly::LoadOptions;
  const auto plain = quatasc::assembly::parse_task(text, "estop.yaml", base, LoadOptions{false});
  for (const std::string& variant : {crlf(text), kBom + text, kBom + crlf(text)}) {
    const auto other = quatasc::assembly::parse_task(variant, "estop_variant.yaml", base, LoadOptions{false});
    EXPECT_EQ(other.name, plain.name);
    EXPECT_EQ(other.states.size(), plain.states.size());
    EXPECT_EQ(other.outputs.size(), plain.outputs.size());
    EXPECT_EQ(other.control.period, plain.control.period);
    EXPECT_EQ(other.robot.urdf, plain.robot.urdf);
    EXPECT_EQ(other.scene, plain.scene);
    ASSERT_FALSE(other.states.empty());
    EXPECT_EQ(other.states.front().name, plain.states.front().name);
    EXPECT_EQ(other.states.back().name, plain.states.back().name);
  }
}

TEST(TextConventions, SceneFileWithCrlfAndBom) {
  const std::string text = read(kData + "/scenes/estop.yaml");
  const quatasc::sim::SceneConfig plain = quatasc::sim::load_scene(kData + "/scenes/estop.yaml");
  for (const auto& [name, variant] :
       {std::pair{std::string("scene_crlf.yaml"), crlf(text)}, std::pair{std::string("scene_bom.yaml"), kBom + text}}) {
    const quatasc::sim::SceneConfig other = quatasc::sim::load_scene(write_temp(name, variant));
    EXPECT_EQ(other.casing.hole_diameter, plain.casing.hole_diameter) << name;
    EXPECT_EQ(other.sensor.linear_stiffness, plain.sensor.linear_stiffness) << name;
    EXPECT_EQ(other.gripper.parts.size(), plain.gripper.parts.size()) << name;
    EXPECT_EQ(other.simulation.substeps, plain.simulation.substeps) << name;
    EXPECT_TRUE(other.X_W_B.isApprox(plain.X_W_B)) << name;
  }
}

TEST(TextConventions, UrdfWithCrlfAndBom) {
  const std::string text = read(kData + "/robots/irb140.urdf");
  using quatasc::robot::load_urdf_string;
  const auto plain = load_urdf_string(text, "base_link", "tool0", "irb140.urdf");
  for (const std::string& variant : {crlf(text), kBom + text}) {
    const auto other = load_urdf_string(variant, "base_link", "tool0", "irb140_variant.urdf");
    ASSERT_EQ(other.dof(), plain.dof());
    for (int i = 0; i < plain.dof(); ++i) {
      const auto k = static_cast<std::size_t>(i);
      EXPECT_EQ(other.joints[k].axis, plain.joints[k].axis);
      EXPECT_TRUE(other.joints[k].X_parent_joint.isApprox(plain.joints[k].X_parent_joint));
      EXPECT_EQ(other.joints[k].upper, plain.joints[k].upper);
    }
    EXPECT_TRUE(other.X_last_tip.isApprox(plain.X_last_tip));
  }
}

}  // namespace
