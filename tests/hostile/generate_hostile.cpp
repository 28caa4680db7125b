// Writes the hostile inputs that are too large or too binary to commit, and the task-file
// copies through which quatasc-bench reads the hostile scenes and URDFs:
//
//   hostile_generate <source dir of tests/hostile> <repo data dir> <output dir>
//
// Output (all under <output dir>; the names are the ones tests/hostile/CMakeLists.txt lists):
//   qp/     binary.qp, huge_line.qp, folder.qp/ (a directory)
//   tasks/  binary.yaml, deep_flow_10000.yaml, deep_map_10000.yaml, deep_not_100.yaml,
//           states_20000.yaml, oversize.yaml, long_name.yaml, folder.yaml/
//   scenes/ binary.yaml, deep_flow_10000.yaml, folder.yaml/
//   urdf/   binary.urdf, deep_xml_100000.urdf, long_attribute.urdf, folder.urdf/
//   scene_tasks/task_for_<scene>.yaml   the e-stop task with `scene:` at each hostile scene
//   urdf_tasks/task_for_<urdf>.yaml     the e-stop task with `robot.urdf:` at each hostile URDF
// Binary garbage comes from a fixed seed, so every run writes the same bytes.

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

void write(const fs::path& path, const std::string& bytes) {
  fs::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) throw std::runtime_error(path.string() + ": cannot write");
}

std::string read(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path.string() + ": cannot read");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string garbage(std::uint64_t seed, std::size_t n) {
  std::mt19937_64 rng(seed);
  std::string s(n, '\0');
  for (char& c : s) c = static_cast<char>(rng() & 0xFF);
  return s;
}

std::string repeat(const std::string& s, int n) {
  std::string out;
  out.reserve(s.size() * static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) out += s;
  return out;
}

// Replaces the first line that starts (after indentation) with `key` by `indent key value`.
std::string set_line(std::string text, const std::string& key, const std::string& value) {
  const std::size_t at = text.find(key);
  if (at == std::string::npos) throw std::runtime_error("base task has no '" + key + "'");
  const std::size_t end = text.find('\n', at);
  return text.replace(at, end - at, key + " " + value);
}

std::string quoted(const fs::path& p) { return "'" + p.string() + "'"; }

// The e-stop task up to its `initial:` line, with absolute robot and scene paths.
std::string task_head(const std::string& base, const fs::path& data) {
  std::string t = set_line(base, "urdf:", quoted(data / "robots" / "irb140.urdf"));
  t = set_line(t, "scene:", quoted(data / "scenes" / "estop.yaml"));
  return t.substr(0, t.find("\ninitial:") + 1);
}

std::string states_20000(const std::string& head) {
  std::string t = head + "initial: s0\nstates:\n";
  const std::string outputs =
      "outputs: {x: {mode: position, position: 0.0}, y: {mode: position, position: 0.003}, "
      "z: {mode: position, position: 0.015}, wx: {mode: position}, wy: {mode: position}}, "
      "orientation: &r {euler: ZYZ, angles_deg: [-90, 36, 90]}";
  constexpr int kStates = 20000;
  for (int i = 0; i < kStates; ++i) {
    // The last state's guard points nowhere: the reader must get through all of them and
    // name that line. State 0 anchors its outputs, orientation and guard condition, the
    // others alias them, so that 20 000 states stay below the 4 MiB file limit.
    const std::string next = i + 1 < kStates ? "s" + std::to_string(i + 1) : "nowhere";
    const std::string body = i == 0 ? "outputs: &o " + outputs.substr(9) : "outputs: *o, orientation: *r";
    const std::string when = i == 0 ? "&w {time_in_state: {at_least: 0.01}}" : "*w";
    t += "  - {name: s" + std::to_string(i) + ", " + body + ", guards: [{when: " + when + ", next: " + next +
         "}], timeout: 1.0}\n";
  }
  return t + "  - {name: done, terminal: success}\n";
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4) {
    std::cerr << "usage: hostile_generate SOURCE_DIR DATA_DIR OUTPUT_DIR\n";
    return 1;
  }
  try {
    const fs::path source = argv[1], data = argv[2], out = argv[3];
    const std::string base_task = read(data / "tasks" / "estop_insertion.yaml");
    const std::string head = task_head(base_task, data);

    // .qp
    write(out / "qp" / "binary.qp", garbage(801, 4096));
    write(out / "qp" / "huge_line.qp", "name " + std::string(8u << 20, 'x') + "\nn 1\n");
    fs::create_directories(out / "qp" / "folder.qp");

    // task files
    write(out / "tasks" / "binary.yaml", garbage(802, 4096));
    write(out / "tasks" / "deep_flow_10000.yaml", "version: " + repeat("[", 10000) + repeat("]", 10000) + "\n");
    write(out / "tasks" / "deep_map_10000.yaml", "version: " + repeat("{a: ", 10000) + "1" + repeat("}", 10000) + "\n");
    {
      // 100 nested `not`: past kMaxConditionDepth (16) but well within yaml-cpp's own limit.
      std::string t = set_line(base_task, "urdf:", quoted(data / "robots" / "irb140.urdf"));
      t = set_line(t, "scene:", quoted(data / "scenes" / "estop.yaml"));
      const std::string guard = "- when: {force: {component: norm, above: 3.0}}";
      const std::size_t at = t.find(guard);
      if (at == std::string::npos) throw std::runtime_error("base task has no search guard");
      t.replace(at, guard.size(),
                "- when: " + repeat("{not: ", 100) + "{force: {component: norm, above: 3.0}}" + repeat("}", 100));
      write(out / "tasks" / "deep_not_100.yaml", t);
    }
    write(out / "tasks" / "states_20000.yaml", states_20000(head));
    write(out / "tasks" / "oversize.yaml",
          repeat("# padding padding padding padding padding padding padding\n", 90000) + base_task);
    write(out / "tasks" / "long_name.yaml",
          head + "states:\n  - {name: " + std::string(1u << 20, 'n') + ", terminal: success}\n");
    fs::create_directories(out / "tasks" / "folder.yaml");

    // scene files
    write(out / "scenes" / "binary.yaml", garbage(803, 4096));
    write(out / "scenes" / "deep_flow_10000.yaml", "world: " + repeat("[", 10000) + repeat("]", 10000) + "\n");
    fs::create_directories(out / "scenes" / "folder.yaml");

    // URDFs
    write(out / "urdf" / "binary.urdf", garbage(804, 4096));
    write(out / "urdf" / "deep_xml_100000.urdf", "<?xml version=\"1.0\"?>\n<robot name=\"deep\">" +
                                                     repeat("<a>", 100000) + repeat("</a>", 100000) + "</robot>\n");
    {
      // A joint the loader rejects (floating) carrying a 4 MB attribute: the message's
      // element-line lookup must cope with it.
      std::string urdf = read(data / "robots" / "irb140.urdf");
      const std::string joint = "<joint name=\"joint_3\" type=\"revolute\">";
      const std::size_t at = urdf.find(joint);
      if (at == std::string::npos) throw std::runtime_error("URDF has no joint_3");
      urdf.replace(at, joint.size(),
                   "<joint name=\"joint_3\" type=\"floating\" pad=\"" + std::string(4u << 20, 'p') + "\">");
      write(out / "urdf" / "long_attribute.urdf", urdf);
    }
    fs::create_directories(out / "urdf" / "folder.urdf");

    // Task copies for the scenes and URDFs: committed, generated and missing ones.
    const auto each = [&](const std::string& kind, const std::string& ext, auto&& make) {
      std::vector<fs::path> files;
      for (const fs::path& dir : {source / kind, out / kind})
        for (const auto& e : fs::directory_iterator(dir))
          if (e.path().extension() == ext) files.push_back(e.path());
      files.push_back(out / kind / ("missing" + ext));
      for (const fs::path& f : files)
        make(f, out / (kind == "scenes" ? "scene_tasks" : "urdf_tasks") / ("task_for_" + f.stem().string() + ".yaml"));
    };
    each("scenes", ".yaml", [&](const fs::path& scene, const fs::path& task) {
      write(task,
            set_line(set_line(base_task, "urdf:", quoted(data / "robots" / "irb140.urdf")), "scene:", quoted(scene)));
    });
    each("urdf", ".urdf", [&](const fs::path& urdf, const fs::path& task) {
      write(task,
            set_line(set_line(base_task, "urdf:", quoted(urdf)), "scene:", quoted(data / "scenes" / "estop.yaml")));
    });
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "hostile_generate: " << e.what() << "\n";
    return 1;
  }
}
