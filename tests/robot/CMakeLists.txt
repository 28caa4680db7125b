# Robot model tests: URDF loading and its errors, FK against the DH tables (IRB140, Panda), Jacobians against
# finite differences, the inertia matrix against kinetic energy, and no heap use in the
# *_into functions.
quatasc_add_gtest(robot_tests
  SOURCES
    urdf_test.cpp
    urdf_inertia_options_test.cpp
    kinematics_test.cpp
    inertia_test.cpp
    panda_test.cpp
  LIBS quatasc_robot quatasc_urdf
  LABELS robot)
target_compile_definitions(robot_tests PRIVATE QUATASC_ROBOT_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")

# Its own executable: the allocation counter's loops are the point of it (kept apart from
# the functional tests so that their allocations never share a process with it).
quatasc_add_gtest(robot_no_allocation_test
  SOURCES no_allocation_test.cpp
  LIBS quatasc_robot quatasc_urdf
  LABELS robot)
target_compile_definitions(robot_no_allocation_test PRIVATE QUATASC_ROBOT_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")

# quatasc-fk reports the lenient load's warning and refuses the file with --strict.
if(TARGET quatasc-fk)
  add_test(NAME robot.fk_inertia_warning
    COMMAND ${CMAKE_COMMAND} -DFK=$<TARGET_FILE:quatasc-fk> -DURDF=${CMAKE_CURRENT_SOURCE_DIR}/data/panda_link6_inertia.urdf
            -P ${CMAKE_CURRENT_SOURCE_DIR}/fk_inertia_warning.cmake)
  set_tests_properties(robot.fk_inertia_warning PROPERTIES LABELS robot TIMEOUT 60)
  # quatasc-fk on the Panda at two configurations whose flange pose follows by hand from the DH table.
  add_test(NAME robot.fk_panda
    COMMAND ${CMAKE_COMMAND} -DFK=$<TARGET_FILE:quatasc-fk> -DURDF=${PROJECT_SOURCE_DIR}/data/robots/panda.urdf
            -P ${CMAKE_CURRENT_SOURCE_DIR}/fk_panda.cmake)
  set_tests_properties(robot.fk_panda PROPERTIES LABELS robot TIMEOUT 60)
endif()
