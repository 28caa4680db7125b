# Robot model tests: URDF loading and its errors, FK against the DH table, Jacobians against
# finite differences, the inertia matrix against kinetic energy, and no heap use in the
# *_into functions.
quatasc_add_gtest(robot_tests
  SOURCES
    urdf_loader_test.cpp
    kinematics_test.cpp
    inertia_test.cpp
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
