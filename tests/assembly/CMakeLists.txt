# Task file and state machine. These tests compile the assembly sources they need (task
# files, state machine) into an object library of their own instead of linking
# quatasc_assembly, which also pulls in the solvers and simulation layers: the
# data-and-logic layer is tested on its own (on the core layers, whose types and weighting
# registry the task-file spec uses).
find_package(yaml-cpp REQUIRED)
file(GLOB QUATASC_ASSEMBLY_TASK_SOURCES CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/src/assembly/task_file*.cpp
  ${PROJECT_SOURCE_DIR}/src/assembly/task_spec.cpp
  ${PROJECT_SOURCE_DIR}/src/assembly/state_machine*.cpp
  ${PROJECT_SOURCE_DIR}/src/assembly/search_pattern.cpp)
add_library(quatasc_assembly_task_objects OBJECT ${QUATASC_ASSEMBLY_TASK_SOURCES})
target_link_libraries(quatasc_assembly_task_objects PUBLIC quatasc_core yaml-cpp PRIVATE quatasc_warnings)
target_include_directories(quatasc_assembly_task_objects PRIVATE ${PROJECT_SOURCE_DIR}/src)

quatasc_add_gtest(assembly_task_file_test
  SOURCES task_file_test.cpp bad_task_test.cpp
  LIBS quatasc_assembly_task_objects
  LABELS assembly)
target_compile_definitions(assembly_task_file_test PRIVATE
  QUATASC_BAD_TASKS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/bad_tasks")

quatasc_add_gtest(assembly_state_machine_test
  SOURCES state_machine_test.cpp state_machine_alloc_test.cpp search_pattern_test.cpp
  LIBS quatasc_assembly_task_objects
  LABELS assembly)

# The e-stop task against the scene file and the robot model (links the sim and URDF layers).
quatasc_add_gtest(assembly_estop_consistency_test
  SOURCES estop_consistency_test.cpp
  LIBS quatasc_assembly_task_objects quatasc_sim quatasc_urdf
  LABELS assembly)

# The whole assembly in the Bullet scene (a few simulated runs: label sim too).
quatasc_add_gtest(assembly_runner_test
  SOURCES runner_test.cpp solver_settings_run_test.cpp
  LIBS quatasc_assembly
  LABELS "assembly;sim")

# Fig. 5-7's gnuplot script for a task's own states, rendered by gnuplot.
quatasc_add_gtest(assembly_plots_test
  SOURCES plots_test.cpp
  LIBS quatasc_assembly
  LABELS assembly)

# The e-stop task on the Panda (7 joints): one nominal simulated run (18 s simulated, as long
# as Runner.NominalCase: the one run that shows the second robot inserts).
quatasc_add_gtest(assembly_panda_runner_test
  SOURCES panda_runner_test.cpp
  LIBS quatasc_assembly quatasc_urdf
  LABELS "assembly;sim")

# The e-stop with priorities and redundancy criteria in its task file inserts (one run).
quatasc_add_gtest(assembly_priorities_runner_test
  SOURCES priorities_runner_test.cpp
  LIBS quatasc_assembly
  LABELS "assembly;sim")

# The spiral search against the plain one, and the inertia weighting with the bounded spin.
quatasc_add_gtest(assembly_search_runner_test
  SOURCES search_runner_test.cpp
  LIBS quatasc_assembly
  LABELS "assembly;sim")

# One draw run with each penetration recovery (the analytic model's jam; two short runs).
quatasc_add_gtest(assembly_penetration_recovery_test
  SOURCES penetration_recovery_run_test.cpp
  LIBS quatasc_assembly
  LABELS "assembly;sim")

# One draw run with and without reorient's lean (two short runs).
quatasc_add_gtest(assembly_reorient_lean_test
  SOURCES reorient_lean_run_test.cpp
  LIBS quatasc_assembly
  LABELS "assembly;sim")

# `quatasc-bench run` on every broken task file: one error line naming file:line, exit 1.
if(TARGET quatasc-bench)
  add_test(NAME assembly.cli_rejects_bad_tasks
    COMMAND ${CMAKE_COMMAND} -DBENCH=$<TARGET_FILE:quatasc-bench> -DDIR=${CMAKE_CURRENT_SOURCE_DIR}/bad_tasks
            -DOUT=${CMAKE_CURRENT_BINARY_DIR}/cli_bad_tasks -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_bad_tasks.cmake)
  set_tests_properties(assembly.cli_rejects_bad_tasks PROPERTIES LABELS assembly TIMEOUT 120)
endif()

# Faults (issue 8): sensor faults, forced QP failures and limits in simulated runs, and
# the detector and injector on their own.
quatasc_add_gtest(assembly_faults_test
  SOURCES faults_test.cpp sensor_monitor_test.cpp
  LIBS quatasc_assembly
  LABELS "assembly;sim")

# MetricsAccumulator's window metrics on synthetic samples (allocation-free add_sample).
quatasc_add_gtest(assembly_run_summary_test
  SOURCES run_summary_test.cpp
  LIBS quatasc_assembly
  LABELS assembly)

# A free output's rate band with a compliant centre: task-file keys, commands, and the
# e-stop controller's spin under a torque about the button axis.
quatasc_add_gtest(assembly_rate_band_test
  SOURCES rate_band_test.cpp
  LIBS quatasc_assembly
  LABELS assembly)

# assembly::Assembly: step() allocation-free through a nominal run (observers included),
# the README's library-use loop against run_assembly (two simulated runs: label sim).
quatasc_add_gtest(assembly_assembly_test
  SOURCES assembly_test.cpp
  LIBS quatasc_assembly quatasc_sim
  LABELS "assembly;sim")

# The adaptive force gain in the scripted press at three sensor stiffnesses (six short
# simulated runs) and the example task with the adaptive press (one nominal run).
quatasc_add_gtest(assembly_adaptive_press_test
  SOURCES adaptive_press_test.cpp
  LIBS quatasc_assembly quatasc_sim
  LABELS "assembly;sim")
target_compile_definitions(assembly_adaptive_press_test PRIVATE
  QUATASC_SOURCE_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}")

# Learning from repetition: 3 repetitions at 2 case poses of the paper task, the baseline,
# the bounds, the speed factors' growth and back-off, the learned dwell, and a time-scaled
# run with a learned feed-forward counted for allocations (docs/learning.md).
quatasc_add_gtest(assembly_repetition_learning_test
  SOURCES repetition_learning_test.cpp
  LIBS quatasc_assembly quatasc_sim
  LABELS "assembly;sim")
if(TARGET quatasc-bench)
  add_test(NAME assembly.cli_learn_needs_repeat COMMAND quatasc-bench run --learn --out "")
  set_tests_properties(assembly.cli_learn_needs_repeat PROPERTIES LABELS assembly
    PASS_REGULAR_EXPRESSION "quatasc-bench run: --learn: needs --repeat N")
  add_test(NAME assembly.cli_repeat_needs_one COMMAND quatasc-bench run --repeat 0 --out "")
  set_tests_properties(assembly.cli_repeat_needs_one PROPERTIES LABELS assembly
    PASS_REGULAR_EXPRESSION "quatasc-bench run: --repeat: expected N >= 1 repetitions, got 0")
  add_test(NAME assembly.cli_speed_growth_range COMMAND quatasc-bench run --repeat 2 --learn --speed-growth 3 --out "")
  set_tests_properties(assembly.cli_speed_growth_range PROPERTIES LABELS assembly
    PASS_REGULAR_EXPRESSION "quatasc-bench run: --speed-growth: learning setting speed_growth: expected a factor in \\(1, 2\\]")
  add_test(NAME assembly.cli_no_speedup_needs_learn COMMAND quatasc-bench run --repeat 2 --no-speedup --out "")
  set_tests_properties(assembly.cli_no_speedup_needs_learn PROPERTIES LABELS assembly
    PASS_REGULAR_EXPRESSION "quatasc-bench run: --no-speedup: only with --learn")
endif()

# Task files parsed once per process and text (an internal header of src/assembly).
quatasc_add_gtest(assembly_parsed_tasks_test
  SOURCES parsed_tasks_test.cpp
  LIBS quatasc_assembly
  LABELS assembly)
target_include_directories(assembly_parsed_tasks_test PRIVATE ${PROJECT_SOURCE_DIR}/src)

# The URDF and the scene file parsed once per process and text (src/assembly/parsed_models.hpp).
quatasc_add_gtest(assembly_parsed_models_test
  SOURCES parsed_models_test.cpp
  LIBS quatasc_assembly
  LABELS assembly)
target_include_directories(assembly_parsed_models_test PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(assembly_parsed_models_test PRIVATE QUATASC_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
                           QUATASC_ROBOT_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/robot/data")
