// The replay page's writer (assembly/replay_page.hpp) without a browser: what a run writes
// beside its log, and the pages of a missing, truncated or NaN-holding log (a message, and
// no run for the page to draw). The template is a stand-in holding only the data marker,
// so these tests need no viewer build; tests/viewer/replay_browser_test.mjs opens real pages.

#include <quatasc/assembly/replay_page.hpp>
#include <quatasc/assembly/runner.hpp>
#include <quatasc/robot/robot_model.hpp>
#include <quatasc/robot/urdf.hpp>
#include <quatasc/sim/scene_config.hpp>

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace quatasc::assembly {
namespace {

namespace fs = std::filesystem;

std::string read(const fs::path& path) {
  std::ifstream f(path, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

void write(const fs::path& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

// The page's column: base64 of little-endian doubles.
std::vector<double> decode_doubles(const std::string& text) {
  const std::string digits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::vector<unsigned char> bytes;
  std::uint32_t word = 0;
  int bits = 0;
  for (const char c : text) {
    if (c == '=') break;
    word = (word << 6) | static_cast<std::uint32_t>(digits.find(c));
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      bytes.push_back(static_cast<unsigned char>(word >> bits));
    }
  }
  std::vector<double> values(bytes.size() / 8);
  for (std::size_t i = 0; i < values.size(); ++i) {
    std::uint64_t v = 0;
    for (int b = 7; b >= 0; --b) v = (v << 8) | bytes[8 * i + static_cast<std::size_t>(b)];
    std::memcpy(&values[i], &v, sizeof v);
  }
  return values;
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream s(line);
  for (std::string f; std::getline(s, f, ',');) fields.push_back(f);
  return fields;
}

// One short run (the approach and the first contact: 1.5 s) into a folder, once for all
// tests, with the stand-in template.
class ReplayPage : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // ctest runs each test in its own process, in parallel: a folder per process.
    root_ = fs::path(QUATASC_BINARY_DIR) / "tests" / ("viewer_page_test." + std::to_string(getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_ / "template");
    write(
        root_ / "template" / "replay_template.html",
        "<html><script type=\"application/json\" id=\"quatasc-replay-data\">/*QUATASC_REPLAY_DATA*/</script></html>\n");
    setenv("QUATASC_VIEWER_DIR", (root_ / "template").c_str(), 1);
    RunOptions o;
    o.task_file = std::string(QUATASC_TEST_DATA_DIR) + "/tasks/estop_insertion.yaml";
    o.max_time = 1.5;
    o.write_plots = false;
    o.out_dir = (root_ / "run").string();
    run_assembly(o);
  }
  // A copy of the run's folder, to damage.
  static fs::path copy_run(const std::string& name) {
    const fs::path dir = root_ / name;
    fs::remove_all(dir);
    fs::copy(root_ / "run", dir);
    return dir;
  }
  static void TearDownTestSuite() { fs::remove_all(root_); }
  static fs::path root_;
};
fs::path ReplayPage::root_;

TEST_F(ReplayPage, ARunWritesItsSceneAndAPageThatHoldsItsLog) {
  const std::string scene = read(root_ / "run" / "replay_scene.json");
  EXPECT_NE(scene.find("\"joints\": [\"joint_1\", \"joint_2\", \"joint_3\", \"joint_4\", \"joint_5\", \"joint_6\"]"),
            std::string::npos)
      << scene.substr(0, 600);
  EXPECT_NE(scene.find("\"tip_link\": \"tool0\""), std::string::npos);
  EXPECT_EQ(scene.find('<'), std::string::npos) << "the URDF's '<' must be escaped inside the page's <script>";
  EXPECT_NE(scene.find("\\u003crobot"), std::string::npos);
  const std::string page = read(root_ / "run" / "replay.html");
  EXPECT_NE(page.find("{\"error\": null, \"runs\": ["), std::string::npos);
  EXPECT_EQ(page.find("/*QUATASC_REPLAY_DATA*/"), std::string::npos);
  // Every sample of q_1 as log.csv has it: the page's column is the doubles the digits read
  // as, bit for bit (base64 of little-endian doubles).
  std::istringstream log(read(root_ / "run" / "log.csv"));
  std::string line;
  std::getline(log, line);
  const std::vector<std::string> names = split(line);
  std::size_t q1 = 0;
  while (names[q1] != "q_1") ++q1;
  std::vector<double> logged;
  while (std::getline(log, line)) logged.push_back(std::strtod(split(line)[q1].c_str(), nullptr));
  const std::string key = "\"q_1\": \"";
  const std::size_t begin = page.find(key);
  ASSERT_NE(begin, std::string::npos);
  const std::size_t end = page.find('"', begin + key.size());
  const std::vector<double> paged = decode_doubles(page.substr(begin + key.size(), end - begin - key.size()));
  ASSERT_EQ(paged.size(), logged.size());
  for (std::size_t i = 0; i < logged.size(); ++i)
    ASSERT_EQ(std::memcmp(&paged[i], &logged[i], sizeof(double)), 0) << "sample " << i + 1;
  EXPECT_NE(page.find("\"states\": [[0, \"go_to_start\"]"), std::string::npos);
}

// The logged button pose (the page draws the button from it) is the button held in the
// gripper: while grasped in free space, the tip is the flange's pose times the sensor and
// the nominal grasp, to within the sensor spring's sag (the tool's weight on 1e4 N/m).
TEST_F(ReplayPage, TheLoggedButtonPoseIsTheButtonInTheGripper) {
  const sim::SceneConfig scene = sim::load_scene(std::string(QUATASC_TEST_DATA_DIR) + "/scenes/estop.yaml");
  const robot::RobotModel model =
      robot::load_urdf(std::string(QUATASC_TEST_DATA_DIR) + "/robots/irb140.urdf", "base_link", "tool0");
  std::istringstream log(read(root_ / "run" / "log.csv"));
  std::string line;
  std::getline(log, line);
  const std::vector<std::string> names = split(line);
  const auto at = [&](const std::vector<std::string>& row, const std::string& name) {
    for (std::size_t i = 0; i < names.size(); ++i)
      if (names[i] == name) return std::stod(row[i]);
    ADD_FAILURE() << "no column " << name;
    return 0.0;
  };
  std::getline(log, line);
  const std::vector<std::string> row = split(line);  // the first sample: in free space
  Eigen::VectorXd q(6);
  for (int j = 0; j < 6; ++j) q[j] = at(row, "q_" + std::to_string(j + 1));
  const Eigen::Isometry3d X_W_T =
      scene.X_W_B * robot::forward_kinematics(model, q) * scene.sensor.X_F_S * scene.gripper.X_G_T_nominal;
  const Eigen::Vector3d p(at(row, "button_x"), at(row, "button_y"), at(row, "button_z"));
  const Eigen::Quaterniond Q(at(row, "button_qw"), at(row, "button_qx"), at(row, "button_qy"), at(row, "button_qz"));
  EXPECT_LT((p - X_W_T.translation()).norm(), 2e-3);
  EXPECT_LT(Q.angularDistance(Eigen::Quaterniond(X_W_T.linear())), 0.02);
  EXPECT_NEAR(Q.norm(), 1.0, 1e-9);
}

TEST_F(ReplayPage, AMissingLogGivesAPageWithTheMessageAndNoRun) {
  const fs::path dir = copy_run("missing");
  fs::remove(dir / "log.csv");
  const std::string error = write_replay_page({{dir.string(), "missing"}}, (dir / "replay.html").string());
  EXPECT_NE(error.find("log.csv: missing"), std::string::npos) << error;
  const std::string page = read(dir / "replay.html");
  EXPECT_NE(page.find("\"error\": \"" + dir.string() + "/log.csv: missing"), std::string::npos) << page;
  EXPECT_NE(page.find("\"runs\": []"), std::string::npos);
  EXPECT_EQ(page.find("\"urdf\""), std::string::npos) << "no robot in a page without a log";
}

TEST_F(ReplayPage, ATruncatedLogIsNamedAsSuch) {
  const fs::path dir = copy_run("truncated");
  const std::string log = read(dir / "log.csv");
  write(dir / "log.csv", log.substr(0, log.size() / 2));  // cut inside a line, as a full disk leaves it
  const std::string error = write_replay_page({{dir.string(), "truncated"}}, (dir / "replay.html").string());
  EXPECT_NE(error.find("truncated"), std::string::npos) << error;
  EXPECT_NE(read(dir / "replay.html").find("\"runs\": []"), std::string::npos);
  // Cut at a line end but inside the header's width: a short last row.
  std::string short_row = log.substr(0, log.find('\n', log.size() / 2));
  short_row = short_row.substr(0, short_row.rfind(',')) + "\n";
  write(dir / "log.csv", short_row);
  const std::string error2 = write_replay_page({{dir.string(), "truncated"}}, (dir / "replay.html").string());
  EXPECT_NE(error2.find("fields where the header has"), std::string::npos) << error2;
}

TEST_F(ReplayPage, ANanInAColumnThePageDrawsIsNamedByLineAndColumn) {
  const fs::path dir = copy_run("nan");
  std::istringstream in(read(dir / "log.csv"));
  std::string out, line;
  std::getline(in, line);
  const std::vector<std::string> names = split(line);
  out = line + "\n";
  for (int n = 2; std::getline(in, line); ++n) {
    std::vector<std::string> fields = split(line);
    if (n == 5)
      for (std::size_t i = 0; i < names.size(); ++i)
        if (names[i] == "q_3") fields[i] = "nan";
    for (std::size_t i = 0; i < fields.size(); ++i) out += (i ? "," : "") + fields[i];
    out += "\n";
  }
  write(dir / "log.csv", out);
  const std::string error = write_replay_page({{dir.string(), "nan"}}, (dir / "replay.html").string());
  EXPECT_NE(error.find("log.csv:5: column 'q_3' is 'nan', not a finite number"), std::string::npos) << error;
  EXPECT_NE(read(dir / "replay.html").find("\"runs\": []"), std::string::npos);
}

TEST_F(ReplayPage, ALogOfAnotherRobotIsRefused) {
  const fs::path dir = copy_run("other_robot");
  std::string scene = read(dir / "replay_scene.json");
  const std::string six = "\"joint_5\", \"joint_6\"]";
  scene.replace(scene.find(six), six.size(), "\"joint_5\"]");  // a five-joint robot's scene
  write(dir / "replay_scene.json", scene);
  const std::string error = write_replay_page({{dir.string(), "other"}}, (dir / "replay.html").string());
  EXPECT_NE(error.find("more joints than the robot's 5"), std::string::npos) << error;
}

TEST_F(ReplayPage, TwoRunsShareAPageAndAThirdIsRefused) {
  const fs::path dir = root_ / "two";
  fs::create_directories(dir);
  const std::string run = (root_ / "run").string();
  EXPECT_EQ(write_replay_page({{run, "first"}, {run, "second"}}, (dir / "page.html").string()), "");
  const std::string page = read(dir / "page.html");
  EXPECT_NE(page.find("\"label\": \"first\""), std::string::npos);
  EXPECT_NE(page.find("\"label\": \"second\""), std::string::npos);
  EXPECT_NE(write_replay_page({{run, "1"}, {run, "2"}, {run, "3"}}, (dir / "page.html").string()), "");
}

TEST_F(ReplayPage, AFileWithoutTheDataMarkerIsNoTemplate) {
  write(root_ / "template" / "replay_template.html", "<html>no marker</html>\n");
  try {
    write_replay_page({{(root_ / "run").string(), "x"}}, (root_ / "x.html").string());
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("replay_template.html: not a replay template"), std::string::npos) << e.what();
  }
  write(root_ / "template" / "replay_template.html",
        "<html><script type=\"application/json\" id=\"quatasc-replay-data\">/*QUATASC_REPLAY_DATA*/</script></html>\n");
}

// Without a viewer a run writes everything but the page and says so once per process (a
// Python sweep of many runs gets one line).
TEST_F(ReplayPage, WithoutAViewerARunWritesAllButThePageAndSaysSoOnce) {
  fs::create_directories(root_ / "no_viewer");
  setenv("QUATASC_VIEWER_DIR", (root_ / "no_viewer").c_str(), 1);
  EXPECT_EQ(replay_template_file(), "");
  RunOptions o;
  o.task_file = std::string(QUATASC_TEST_DATA_DIR) + "/tasks/estop_insertion.yaml";
  o.max_time = 0.2;
  o.write_plots = false;
  ::testing::internal::CaptureStderr();
  for (const char* name : {"first", "second"}) {
    o.out_dir = (root_ / "no_viewer" / name).string();
    run_assembly(o);
  }
  const std::string said = ::testing::internal::GetCapturedStderr();
  setenv("QUATASC_VIEWER_DIR", (root_ / "template").c_str(), 1);
  const std::string line = "no replay.html beside the logs: this build has no viewer";
  EXPECT_NE(said.find(line), std::string::npos) << said;
  EXPECT_EQ(said.find(line, said.find(line) + 1), std::string::npos) << "said more than once: " << said;
  for (const char* name : {"first", "second"}) {
    EXPECT_TRUE(fs::exists(root_ / "no_viewer" / name / "log.csv"));
    EXPECT_TRUE(fs::exists(root_ / "no_viewer" / name / "summary.json"));
    EXPECT_FALSE(fs::exists(root_ / "no_viewer" / name / "replay.html"));
  }
}

}  // namespace
}  // namespace quatasc::assembly
