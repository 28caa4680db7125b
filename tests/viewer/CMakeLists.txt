# The replay page (issue 30). The writer's checks run in every build (a stand-in template);
# the pages themselves in headless Chromium (label viewer), with QUATASC_WITH_VIEWER.
quatasc_add_gtest(viewer_page_test
  SOURCES replay_page_test.cpp
  LIBS quatasc_assembly
  LABELS "viewer;sim")
quatasc_add_gtest(viewer_pair_replay_test
  SOURCES pair_replay_test.cpp
  LIBS quatasc_study
  LABELS "viewer")

if(NOT QUATASC_WITH_VIEWER OR NOT TARGET quatasc-bench)
  message(STATUS "browser tests of the replay page left out: QUATASC_WITH_VIEWER is OFF")
  return()
endif()
# Python's assembly.run(out_dir=...) writes the page too (label python: it needs the module).
if(TARGET quatasc_python)
  add_test(NAME viewer.python_run_page COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/python_run_page.py
           ${CMAKE_CURRENT_BINARY_DIR}/runs/python)
  set_tests_properties(viewer.python_run_page PROPERTIES LABELS "viewer;sim;python" TIMEOUT 120
                       ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python")
endif()

find_program(QUATASC_CHROMIUM chromium)
if(NOT QUATASC_CHROMIUM)
  message(STATUS "browser tests of the replay page left out: no chromium (apt-get install chromium)")
  return()
endif()

# The reference the pages are held to: quatasc's own C++ forward kinematics of the log's q.
add_executable(quatasc-viewer-fk-reference fk_reference.cpp)
target_link_libraries(quatasc-viewer-fk-reference PRIVATE quatasc_assembly quatasc_warnings)

set(viewer_work ${CMAKE_CURRENT_BINARY_DIR}/runs)
set(viewer_test node ${CMAKE_CURRENT_SOURCE_DIR}/replay_browser_test.mjs)
set(viewer_args --viewer ${QUATASC_VIEWER_SOURCE_DIR} --fk $<TARGET_FILE:quatasc-viewer-fk-reference>
    --bench $<TARGET_FILE:quatasc-bench>)
set(viewer_env QUATASC_CHROMIUM=${QUATASC_CHROMIUM} QUATASC_VIEWER_DIR=${QUATASC_VIEWER_BUILD_DIR})
set(irb140_task ${PROJECT_SOURCE_DIR}/data/tasks/estop_insertion.yaml)
set(panda_task ${PROJECT_SOURCE_DIR}/data/tasks/estop_insertion_panda.yaml)

# The runs the pages show: the default run, the same under the identity weighting, the Panda.
add_test(NAME viewer.run_default COMMAND quatasc-bench run -q --out ${viewer_work}/default)
add_test(NAME viewer.run_identity COMMAND quatasc-bench run -q --weighting identity --out ${viewer_work}/identity)
add_test(NAME viewer.run_panda COMMAND quatasc-bench run -q --task ${panda_task} --out ${viewer_work}/panda)
set_tests_properties(viewer.run_default PROPERTIES FIXTURES_SETUP viewer_default)
set_tests_properties(viewer.run_identity PROPERTIES FIXTURES_SETUP viewer_identity)
set_tests_properties(viewer.run_panda PROPERTIES FIXTURES_SETUP viewer_panda)

add_test(NAME viewer.default_page COMMAND ${viewer_test} page ${viewer_args} --task ${irb140_task}
         --run ${viewer_work}/default --screenshot ${CMAKE_CURRENT_BINARY_DIR}/replay_reorient.png)
set_tests_properties(viewer.default_page PROPERTIES FIXTURES_REQUIRED viewer_default)
add_test(NAME viewer.panda_page COMMAND ${viewer_test} page ${viewer_args} --task ${panda_task}
         --run ${viewer_work}/panda)
set_tests_properties(viewer.panda_page PROPERTIES FIXTURES_REQUIRED viewer_panda)
add_test(NAME viewer.side_by_side COMMAND ${viewer_test} side ${viewer_args} --task ${irb140_task}
         --run ${viewer_work}/default --task2 ${irb140_task} --run2 ${viewer_work}/identity --work ${viewer_work}/side)
set_tests_properties(viewer.side_by_side PROPERTIES FIXTURES_REQUIRED "viewer_default;viewer_identity")
add_test(NAME viewer.bad_logs COMMAND ${viewer_test} bad ${viewer_args} --run ${viewer_work}/default
         --work ${viewer_work}/bad)
set_tests_properties(viewer.bad_logs PROPERTIES FIXTURES_REQUIRED viewer_default)

# Any URDF with primitive visuals: the default run's URDF given a box, a cylinder and a sphere.
add_test(NAME viewer.primitive_visuals COMMAND ${viewer_test} visuals ${viewer_args} --task ${irb140_task}
         --run ${viewer_work}/default --work ${viewer_work}/visuals)
set_tests_properties(viewer.primitive_visuals PROPERTIES FIXTURES_REQUIRED viewer_default)
add_test(NAME viewer.compare_pair COMMAND ${viewer_test} compare ${viewer_args} --task ${irb140_task}
         --work ${viewer_work}/compare)

# A run against a robot over EGM (the loopback robot, link cut at 4 s) writes its page too.
if(TARGET quatasc-sim-robot)
  add_test(NAME viewer.run_egm COMMAND ${CMAKE_COMMAND} -DROBOT=$<TARGET_FILE:quatasc-sim-robot>
           -DBENCH=$<TARGET_FILE:quatasc-bench> -DOUT=${viewer_work}/egm -DPORT=17510
           -P ${CMAKE_CURRENT_SOURCE_DIR}/egm_run.cmake)
  set_tests_properties(viewer.run_egm PROPERTIES FIXTURES_SETUP viewer_egm LABELS "viewer;browser;hardware" TIMEOUT 180)
  add_test(NAME viewer.egm_page COMMAND ${viewer_test} robot ${viewer_args} --task ${irb140_task}
           --run ${viewer_work}/egm)
  set_tests_properties(viewer.egm_page PROPERTIES FIXTURES_REQUIRED viewer_egm LABELS "viewer;browser;hardware" TIMEOUT 180
                       ENVIRONMENT "${viewer_env}" RESOURCE_LOCK viewer_browser)
endif()

set(viewer_tests viewer.run_default viewer.run_identity viewer.run_panda viewer.default_page viewer.panda_page
    viewer.side_by_side viewer.bad_logs viewer.primitive_visuals viewer.compare_pair)
set_tests_properties(${viewer_tests} PROPERTIES LABELS "viewer;browser;sim" TIMEOUT 180 ENVIRONMENT "${viewer_env}")
# One browser at a time: software WebGL takes every core it gets.
set_tests_properties(viewer.default_page viewer.panda_page viewer.side_by_side viewer.bad_logs viewer.primitive_visuals
                     viewer.compare_pair PROPERTIES
                     RESOURCE_LOCK viewer_browser)

