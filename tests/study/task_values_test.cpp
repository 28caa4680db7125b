// Task-file numbers by key path: found by name, index and key; replaced with every other
// byte kept; and each wrong path answered with what is there instead.

#include <quatasc/study/task_values.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

namespace quatasc::study {
namespace {

const std::string kText =
    "# a comment that must survive\n"
    "gains:\n"
    "  z: {position: 2.0, force: 5.0e-4}   # force gain\n"
    "states:\n"
    "  - name: search\n"
    "    outputs:\n"
    "      z: {mode: velocity, velocity: -0.01}\n"
    "    guards:\n"
    "      - when: {force: {component: norm, above: 3.0}}\n"
    "        next: centre\n"
    "    timeout: 5.0\n"
    "  - name: centre\n"
    "    outputs:\n"
    "      z: {mode: force, force: 10.0}\n"
    "    timeout: 6\n";

std::string error_of(const std::string& path) {
  try {
    find_task_value(kText, path);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(TaskValues, FindsNumbersByKeyNameAndIndex) {
  EXPECT_DOUBLE_EQ(find_task_value(kText, "gains.z.force").value, 5.0e-4);
  EXPECT_EQ(find_task_value(kText, "gains.z.force").line, 3);
  EXPECT_DOUBLE_EQ(find_task_value(kText, "states.search.outputs.z.velocity").value, -0.01);
  EXPECT_DOUBLE_EQ(find_task_value(kText, "states.search.guards.0.when.force.above").value, 3.0);
  EXPECT_DOUBLE_EQ(find_task_value(kText, "states.1.timeout").value, 6.0);
  EXPECT_DOUBLE_EQ(find_task_value(kText, "states.centre.outputs.z.force").value, 10.0);
}

TEST(TaskValues, ReplacesOnlyTheNumbers) {
  const std::string out = replace_task_values(
      kText, {{"gains.z.force", 1.25e-3}, {"states.search.outputs.z.velocity", -0.02}, {"states.1.timeout", 4.5}});
  std::string expected = kText;
  expected.replace(expected.find("5.0e-4"), 6, "0.00125");
  expected.replace(expected.find("-0.01"), 5, "-0.02");
  expected.replace(expected.rfind("timeout: 6"), 10, "timeout: 4.5");
  EXPECT_EQ(out, expected);
  EXPECT_DOUBLE_EQ(find_task_value(out, "gains.z.force").value, 1.25e-3);
  // A value that needs 17 digits reads back bit for bit.
  const double awkward = 0.1 + 0.2;
  EXPECT_EQ(find_task_value(replace_task_values(kText, {{"gains.z.force", awkward}}), "gains.z.force").value, awkward);
}

TEST(TaskValues, ATunedFilesChangedLinesSayInTheirCommentsWhatTheNumbersWere) {
  const std::string text =
      "gains:\n"
      "  z: {position: 2.0, force: 5.0e-4}   # force gain\n"
      "  wx: {position: 2.0, torque: 0.05}   #gain about x\n"
      "  wy: {position: 2.0}\n"
      "states:\n"
      "  - name: release\n"
      "    outputs:\n"
      "      z: {mode: velocity, velocity: 0.02}  # [m/s] 20 mm/s up\n"
      "      x: {mode: velocity, velocity: 0.0, note: 'a # in quotes'}\n"
      "      y: {mode: velocity, velocity: 0.0, note: \"a \\\" # in quotes\"}\n"
      "      wx: {mode: velocity, velocity: 0.0, note: it's a plain word}   # wx's\n"
      "    timeout: 5.0   # (tuned from 4.0) written for 4 s\n"
      "    dwell: 1.0     #\n";
  const std::string out =
      replace_task_values(text,
                          {{"states.release.outputs.z.velocity", 0.1},
                           {"gains.z.position", 10.0},
                           {"gains.z.force", 1e-3},
                           {"gains.wx.position", 2.0},                   // unchanged: its comment stays
                           {"gains.wy.position", 3.0},                   // no comment to mark
                           {"states.release.outputs.x.velocity", 0.5},   // '#' inside quotes
                           {"states.release.outputs.y.velocity", 0.5},   // ... after an escaped quote
                           {"states.release.outputs.wx.velocity", 0.5},  // an apostrophe opens nothing
                           {"states.release.timeout", 6.0},              // marked before
                           {"states.release.dwell", 2.0}},               // an empty comment
                          ChangedLineComments::kMarkTunedFrom);
  EXPECT_EQ(out,
            "gains:\n"
            "  z: {position: 10, force: 0.001}   # (tuned: position from 2.0, force from 5.0e-4) force gain\n"
            "  wx: {position: 2, torque: 0.05}   #gain about x\n"
            "  wy: {position: 3}\n"
            "states:\n"
            "  - name: release\n"
            "    outputs:\n"
            "      z: {mode: velocity, velocity: 0.1}  # (tuned: velocity from 0.02) [m/s] 20 mm/s up\n"
            "      x: {mode: velocity, velocity: 0.5, note: 'a # in quotes'}\n"
            "      y: {mode: velocity, velocity: 0.5, note: \"a \\\" # in quotes\"}\n"
            "      wx: {mode: velocity, velocity: 0.5, note: it's a plain word}   # (tuned: velocity from 0.0) wx's\n"
            "    timeout: 6   # (tuned from 4.0) written for 4 s\n"
            "    dwell: 2     # (tuned: dwell from 1.0)\n");
  // Without the mark only the numbers change; with it, a comment without a space after '#'.
  EXPECT_EQ(replace_task_values(text, {{"states.release.outputs.z.velocity", 0.1}}),
            std::string(text).replace(text.find("0.02"), 4, "0.1"));
  EXPECT_EQ(replace_task_values("a: 1 #x\nb: 2\n", {{"a", 5.0}}, ChangedLineComments::kMarkTunedFrom),
            "a: 5 # (tuned: a from 1) x\nb: 2\n");
  // Two changed numbers of one line whose keys end alike are named by their whole paths.
  EXPECT_EQ(replace_task_values("p: {a: {g: 1}, b: {g: 2}}  # gains\n", {{"p.a.g", 3.0}, {"p.b.g", 4.0}},
                                ChangedLineComments::kMarkTunedFrom),
            "p: {a: {g: 3}, b: {g: 4}}  # (tuned: p.a.g from 1, p.b.g from 2) gains\n");
}

TEST(TaskValues, WrongPathsSayWhatIsThere) {
  EXPECT_NE(error_of("gains.q.force").find("'gains' has no key 'q'; its keys are [z]"), std::string::npos);
  EXPECT_NE(error_of("states.serch.timeout").find("no element named 'serch'; its elements are [search, centre]"),
            std::string::npos);
  EXPECT_NE(error_of("states.7.timeout").find("has 2 elements, no element 7"), std::string::npos);
  EXPECT_NE(error_of("states.search.outputs.z.mode").find("not a plain number"), std::string::npos);
  EXPECT_NE(error_of("states.search.outputs").find("not a plain scalar"), std::string::npos);
  EXPECT_NE(error_of("gains..force").find("empty segment"), std::string::npos);
  EXPECT_NE(error_of("gains.z.force.x").find("not a map or a list"), std::string::npos);
  EXPECT_THROW(replace_task_values(kText, {{"gains.z.force", 1.0}, {"gains.z.force", 2.0}}), std::invalid_argument);
  EXPECT_THROW(replace_task_values(kText, {{"states.search.timeout", 1.0}, {"states.0.timeout", 2.0}}),
               std::invalid_argument);
  EXPECT_THROW(replace_task_values(kText, {{"gains.z.force", std::nan("")}}), std::invalid_argument);
  EXPECT_THROW(find_task_value("a: [1, 2", "a.0"), std::invalid_argument);
}

TEST(TaskValues, WordsAreReplacedToo) {
  const std::string out = replace_task_words(kText, {{"states.search.guards.0.next", "spiral"}});
  EXPECT_EQ(find_task_word(out, "states.search.guards.0.next"), "spiral");
  EXPECT_THROW(replace_task_words(kText, {{"states.search.guards.0.next", "two words"}}), std::invalid_argument);
}

TEST(TaskValues, QuotedWordsInBlockAndFlowStyleAreFoundAndReplacedInTheirQuotes) {
  const std::string text =
      "robot: {urdf: \"../robots/my robot.urdf\", base_link: base}  # flow, double quotes\n"
      "scene: '../scenes/it''s.yaml'\n"
      "name: \"a \\\"b\\\"\"\n"
      "plain: {file: ../x.yaml, other: 1}\n";
  EXPECT_EQ(find_task_word(text, "robot.urdf"), "../robots/my robot.urdf");
  EXPECT_EQ(find_task_word(text, "scene"), "../scenes/it's.yaml");
  EXPECT_EQ(find_task_word(text, "name"), "a \"b\"");
  EXPECT_EQ(find_task_word(text, "plain.file"), "../x.yaml");
  const std::string out = replace_task_words(
      text, {{"robot.urdf", "../../robots/my robot.urdf"}, {"scene", "../../it's.yaml"}, {"plain.file", "y.yaml"}});
  EXPECT_EQ(out,
            "robot: {urdf: \"../../robots/my robot.urdf\", base_link: base}  # flow, double quotes\n"
            "scene: '../../it''s.yaml'\n"
            "name: \"a \\\"b\\\"\"\n"
            "plain: {file: y.yaml, other: 1}\n");
  EXPECT_EQ(find_task_word(replace_task_words(text, {{"name", "c\\\"d"}}), "name"), "c\\\"d");
  EXPECT_THROW(replace_task_words(text, {{"scene", "two\nlines"}}), std::invalid_argument);
  // A number stays plain-only: a quoted "0.5" is a string.
  EXPECT_THROW(find_task_value("k: \"0.5\"\n", "k"), std::invalid_argument);
}

}  // namespace
}  // namespace quatasc::study
