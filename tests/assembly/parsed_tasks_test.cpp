// Task files parsed once per process and text (src/assembly/parsed_tasks.hpp): the spec is
// the one a fresh parse gives, an edited file or another text is parsed again, and a text
// that fails fails every time with the same message.

#include "assembly/parsed_tasks.hpp"

#include <quatasc/assembly/runner.hpp>
#include <quatasc/assembly/task_file.hpp>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <unistd.h>

namespace quatasc::assembly::detail {
namespace {

namespace fs = std::filesystem;

std::string read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string with_first_timeout(std::string text, const std::string& value) {
  const std::string key = "timeout: 10.0";
  const std::size_t at = text.find(key);
  EXPECT_NE(at, std::string::npos);
  return text.replace(at, key.size(), "timeout: " + value);
}

// A copy of the shipped task in a folder of its own, with the robots and scenes it names.
struct TaskCopy {
  fs::path dir = fs::temp_directory_path() / ("quatasc_parsed_tasks_" + std::to_string(::getpid()));
  std::string file = (dir / "tasks" / "task.yaml").string();
  TaskCopy() {
    const fs::path data = fs::path(default_task_file()).parent_path().parent_path();
    fs::create_directories(dir / "tasks");
    fs::create_directory_symlink(data / "robots", dir / "robots");
    fs::create_directory_symlink(data / "scenes", dir / "scenes");
    write(read(default_task_file()));
  }
  ~TaskCopy() { fs::remove_all(dir); }
  void write(const std::string& text) const { std::ofstream(file, std::ios::binary) << text; }
};

TEST(ParsedTasks, TheSpecIsAFreshParsesAndAnEditedFileIsParsedAgain) {
  const TaskCopy copy;
  const TaskSpec fresh = load_task_file(copy.file);
  const TaskSpec first = parsed_task(copy.file, ""), again = parsed_task(copy.file, "");
  ASSERT_EQ(first.states.size(), fresh.states.size());
  for (std::size_t i = 0; i < fresh.states.size(); ++i) {
    EXPECT_EQ(first.states[i].name, fresh.states[i].name);
    EXPECT_EQ(first.states[i].timeout, fresh.states[i].timeout);
    EXPECT_EQ(again.states[i].timeout, fresh.states[i].timeout);
  }
  EXPECT_EQ(first.source_file, copy.file);
  EXPECT_EQ(first.robot.urdf, fresh.robot.urdf);
  EXPECT_EQ(first.scene, fresh.scene);
  const double shipped = fresh.states[0].timeout;
  ASSERT_EQ(shipped, 10.0);

  copy.write(with_first_timeout(read(copy.file), "12.5"));  // the file edited between two runs
  EXPECT_EQ(parsed_task(copy.file, "").states[0].timeout, 12.5);
  // A text standing in for the file is its own entry, and the file's stays as it is now.
  EXPECT_EQ(parsed_task(copy.file, with_first_timeout(read(default_task_file()), "7.0")).states[0].timeout, 7.0);
  EXPECT_EQ(parsed_task(copy.file, "").states[0].timeout, 12.5);
}

TEST(ParsedTasks, ATextThatFailsFailsEveryTimeWithTheSameMessage) {
  const std::string path = default_task_file();
  const std::string bad = with_first_timeout(read(path), "-1.0");
  std::string messages[2];
  for (std::string& m : messages) {
    try {
      parsed_task(path, bad);
      ADD_FAILURE() << "a negative timeout was accepted";
    } catch (const TaskFileError& e) {
      m = e.what();
    }
  }
  EXPECT_EQ(messages[0], messages[1]);
  EXPECT_NE(messages[0].find(path + ":"), std::string::npos) << messages[0];
  EXPECT_NE(messages[0].find("timeout"), std::string::npos) << messages[0];
  EXPECT_THROW(parsed_task("/nonexistent/task.yaml", ""), TaskFileError);
}

// A path that cannot be read as a task file gets load_task_file's own message.
TEST(ParsedTasks, AFolderOrAMissingFileGetsLoadTaskFilesMessage) {
  for (const std::string path : {fs::temp_directory_path().string(), std::string("/nonexistent/task.yaml")}) {
    std::string ours, theirs;
    try {
      parsed_task(path, "");
    } catch (const TaskFileError& e) {
      ours = e.what();
    }
    try {
      load_task_file(path);
    } catch (const TaskFileError& e) {
      theirs = e.what();
    }
    EXPECT_FALSE(theirs.empty()) << path;
    EXPECT_EQ(ours, theirs) << path;
  }
}

// The file is read in blocks: one of exactly the size limit is read whole (its last block
// full), one byte more gets load_task_file's size message.
TEST(ParsedTasks, AFileOfTheSizeLimitIsReadWholeAndOneByteMoreIsRefused) {
  const TaskCopy copy;
  const std::string shipped = read(default_task_file());
  ASSERT_LT(shipped.size() + 3, kMaxTaskFileBytes);
  const auto padded = [&](std::size_t size) {
    return shipped + "#" + std::string(size - shipped.size() - 2, 'x') + "\n";
  };
  copy.write(padded(kMaxTaskFileBytes));
  ASSERT_EQ(fs::file_size(copy.file), kMaxTaskFileBytes);
  EXPECT_EQ(parsed_task(copy.file, "").states.size(), load_task_file(default_task_file()).states.size());

  copy.write(padded(kMaxTaskFileBytes + 1));
  std::string ours, theirs;
  try {
    parsed_task(copy.file, "");
  } catch (const TaskFileError& e) {
    ours = e.what();
  }
  try {
    load_task_file(copy.file);
  } catch (const TaskFileError& e) {
    theirs = e.what();
  }
  EXPECT_NE(theirs.find("bytes; a task file has at most"), std::string::npos) << theirs;
  EXPECT_EQ(ours, theirs);
}

}  // namespace
}  // namespace quatasc::assembly::detail
