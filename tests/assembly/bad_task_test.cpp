// Every file in bad_tasks/ is a small task broken in one way; each must be rejected with
// a TaskFileError whose message is "path:line: <expected>" (no line for whole-file
// problems). The table lists the whole expected message after the prefix where it is
// ours, and its start where the rest comes from yaml-cpp.

#include <quatasc/assembly/task_file.hpp>

#include <gtest/gtest.h>

#include <filesystem>

namespace qa = quatasc::assembly;

namespace {

struct BadTask {
  const char* file;
  int line;  // 0: the message has no line
  const char* message;
  bool prefix_only = false;  // message is only the start (the rest is the YAML parser's)
};

const BadTask kBadTasks[] = {
    {"unknown_key", 24,
     "state 'approach': unknown key 'timout'; valid keys are [name, description, terminal, outputs, orientation, "
     "pattern, guards, timeout, actions]"},
    {"unknown_output", 21, "state 'approach': unknown output 'zz'; outputs are [z, wx]"},
    {"dangling_next", 22,
     "state 'approach': guards[0]: next: unknown state 'finish'; states are [approach, done, safe_stop]"},
    {"unreachable_state", 27, "state 'orphan' is unreachable: no guard leads to it from 'approach'"},
    {"dangling_cycle", 29,
     "state 'loop1' is dangling: no chain of guards leads from it to a terminal state, so only its timeout would end "
     "the run"},
    {"missing_field", 3, "control: missing field 'period'"},
    {"wrong_type", 24, "state 'approach': timeout: expected a number, got a sequence"},
    {"degrees_without_deg", 7,
     "frames.o1.orientation.angles: -90 is outside [-2pi, 2pi] rad; use angles_deg for degrees or give radians"},
    {"nan_number", 19, "state 'approach': output 'z': velocity: '.nan' is not a finite number"},
    {"zero_axis", 8, "chain.f1_f2[0].translation.axis: the axis is zero; give a unit vector"},
    {"non_unit_axis", 8,
     "chain.f1_f2[0].translation.axis: the axis has length 1.41421, not 1; give a unit vector, e.g. [0.707107, "
     "0.707107, 0]"},
    {"duplicate_state", 27, "state 'approach' is defined twice (first at line 17)"},
    {"empty", 0,
     "the task file is empty; a task needs at least robot, scene, control, frames, chain, outputs and states"},
    {"binary", 3, "not a text file (NUL byte at offset 8)"},
    {"invalid_utf8", 17, "not a UTF-8 text file (invalid byte 0xe9 at offset 365)"},
    {"deep_yaml", 3, "invalid YAML: ", true},
    {"deep_conditions", 22,
     "state 'approach': guards[0].when.not.not.not.not.not.not.not.not.not.not.not.not.not.not.not.not: conditions "
     "are nested deeper than 16 levels"},
    {"mode_key_mismatch", 19,
     "state 'approach': output 'z': mode velocity takes [velocity, velocity_deg], not 'force'"},
    {"deg_on_length", 19,
     "state 'approach': output 'z': 'velocity_deg' applies to angles only; output 'z' is a length, give 'velocity' "
     "[m/s]"},
    {"force_on_rotation", 20,
     "state 'approach': output 'wx': mode force applies to length outputs; 'wx' is rotational, use torque"},
    {"missing_orientation", 17,
     "state 'approach': outputs [wx] are in position mode; give the complete orientation reference 'orientation' "
     "(euler + angles_deg, quaternion_wxyz, or hold)"},
    {"unknown_sequence", 9,
     "chain.f1_f2[1].euler.sequence: unknown Euler sequence 'ZZY'; valid sequences are [XYX, XZX, YXY, YZY, ZXZ, "
     "ZYZ, XYZ, XZY, YXZ, YZX, ZXY, ZYX]"},
    {"quoted_number", 3, "control.period: expected a number, got the quoted string \"0.004\""},
    {"invalid_yaml", 5, "invalid YAML: ", true},
    {"unknown_flag", 22, "state 'approach': guards[0].when: flag: unknown flag 'gripper_open'; flags are []"},
    {"reached_needs_position", 22,
     "state 'approach': guards[0].when: reached: output 'z' is in velocity mode in state 'approach'; reached needs "
     "position mode"},
    {"missing_gain", 19, "state 'approach': output 'z': mode force needs a gain; give gains.z.force or 'gain' here"},
    {"no_success_reachable", 0, "states: no state with 'terminal: success' is reachable from 'approach'"},
    {"negative_timeout", 24, "state 'approach': timeout: must be positive, got -1"},
    {"duplicate_key", 3, "task.scene: duplicate key"},
    {"initial_q_degrees", 1,
     "robot.initial_q[1]: 20 is outside [-2pi, 2pi] rad; use initial_q_deg for degrees or give radians"},
    {"priority_zero", 11, "outputs[0].priority: expected a priority level from 1 (the most important) to 16, got 0"},
    {"priority_text", 11, "outputs[0].priority: expected an integer, got 'high'"},
    {"priority_on_free", 20, "state 'approach': output 'wx': mode free has no row to give a priority"},
    {"priority_and_weight", 19,
     "state 'approach': output 'z': a weighted (soft) row is part of the final cost, not of a priority level; give "
     "'weight' or 'priority', not both"},
    {"output_priority_and_state_weight", 19,
     "state 'approach': output 'z': a weighted (soft) row is part of the final cost, but output 'z' has a priority "
     "level; give the state 'weight' or the output 'priority', not both"},
    // The start of the list only: a criterion registered later is listed after these.
    {"unknown_criterion", 6,
     "control.redundancy[0].criterion: unknown criterion 'joint_limit'; valid criteria are [joint_limits, "
     "manipulability, posture, kinetic_energy",
     true},
    {"criterion_without_weight", 6, "control.redundancy[0]: missing field 'weight'"},
    {"target_on_joint_limits", 6, "control.redundancy[0]: 'q' is the target of criterion posture, not of joint_limits"},
    {"redundancy_not_a_list", 5, "control.redundancy: expected a sequence, got 'joint_limits'"},
    {"negative_criterion_weight", 6, "control.redundancy[0].weight: must be positive, got -2"},
    {"top_level_list", 1, "task: expected a map of sections (robot, scene, ...) at the top level, got a sequence"},
    {"adaptive_unknown_key", 14,
     "gains.z.adaptive: unknown key 'bandwith_hz'; valid keys are [bandwidth_hz, k_min, k_max, min_step, contact, "
     "forgetting, gain_min, gain_max, tolerance]"},
    {"adaptive_missing_field", 14, "gains.z.adaptive: missing field 'k_max'"},
    {"adaptive_stiffness_range", 14, "gains.z.adaptive.k_max: must be greater than k_min (10000 N/m), got 1000"},
    {"adaptive_unstable", 14,
     "gains.z.adaptive: gain_max x k_max x control.period = 0.628319 x 100000 N/m x 0.004 s = 251.327 is not below 2: "
     "the sampled force loop (pole 1 - K k h) would be unstable at the stiffest contact; lower gain_max (default "
     "bandwidth / k_min), bandwidth_hz or k_max"},
    {"adaptive_forgetting", 14,
     "gains.z.adaptive.forgetting: expected a factor in [0.75, 1] (1: no forgetting; below 0.75 the memory is under 4 "
     "updates), got 1.5"},
    {"adaptive_negative_contact", 14,
     "gains.z.adaptive.contact: must be at least 0 N (0: every sample counts as contact), got -1"},
    {"adaptive_zero_bandwidth", 14, "gains.z.adaptive.bandwidth_hz: must be positive, got 0"},
    {"adaptive_gain_bounds", 14, "gains.z.adaptive: gain_max (0.0001) must not be below gain_min (0.001)"},
    {"adaptive_on_position_mode", 19,
     "state 'approach': output 'z': 'adaptive' is a force or torque gain; mode position has none"},
    {"adaptive_off_without_default", 19,
     "state 'approach': output 'z': 'adaptive: false' turns off gains.z.adaptive, which the task does not give"},
    {"adaptive_true", 19,
     "state 'approach': output 'z': adaptive: 'true' says nothing; give the settings {bandwidth_hz, k_min, k_max, "
     "min_step, contact, ...}, or 'false' to turn the output's off here"},
    {"adaptive_not_a_map", 14, "gains.z.adaptive: expected a map, got a sequence"},
};

class BadTaskFile : public ::testing::TestWithParam<BadTask> {};

std::string name_of(const ::testing::TestParamInfo<BadTask>& info) { return info.param.file; }

}  // namespace

TEST_P(BadTaskFile, IsRejectedWithFileLineAndField) {
  const BadTask& bad = GetParam();
  const std::string path = std::string(QUATASC_BAD_TASKS_DIR) + "/" + bad.file + ".yaml";
  ASSERT_TRUE(std::filesystem::exists(path)) << path;
  qa::LoadOptions options;
  options.check_files_exist = false;
  try {
    qa::load_task_file(path, options);
    FAIL() << bad.file << " was accepted";
  } catch (const qa::TaskFileError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.line(), bad.line) << e.what();
    const std::string prefix = path + (bad.line ? ":" + std::to_string(bad.line) : std::string()) + ": ";
    const std::string what = e.what();
    ASSERT_EQ(what.substr(0, prefix.size()), prefix) << what;
    if (bad.prefix_only) {
      EXPECT_EQ(what.substr(prefix.size(), std::string(bad.message).size()), bad.message) << what;
      EXPECT_GT(what.size(), prefix.size() + std::string(bad.message).size()) << what;
    } else {
      EXPECT_EQ(what.substr(prefix.size()), bad.message);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(AllBadTasks, BadTaskFile, ::testing::ValuesIn(kBadTasks), name_of);

TEST(BadTaskFiles, EveryFileInTheFolderIsInTheTable) {
  std::size_t files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(QUATASC_BAD_TASKS_DIR)) {
    ++files;
    const std::string stem = entry.path().stem().string();
    bool listed = false;
    for (const BadTask& b : kBadTasks) listed = listed || stem == b.file;
    EXPECT_TRUE(listed) << stem;
  }
  EXPECT_EQ(files, std::size(kBadTasks));
  EXPECT_GE(files, 12u);
}
