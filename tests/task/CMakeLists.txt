quatasc_add_gtest(task_tests
  SOURCES estop_constraints_test.cpp orientation_control_test.cpp force_test.cpp closed_loop_test.cpp jf_inverse_test.cpp
          task_builder_test.cpp
  LIBS quatasc_task quatasc_robot quatasc_urdf quatasc_test_pseudoinverse LABELS task)
quatasc_add_gtest(task_no_allocation_test
  SOURCES no_allocation_test.cpp
  LIBS quatasc_task quatasc_robot quatasc_urdf quatasc_test_pseudoinverse LABELS task)
quatasc_add_gtest(task_readme_example
  SOURCES readme_example.cpp
  LIBS quatasc_task quatasc_robot quatasc_urdf LABELS task)
# The adaptive force gain's estimator on a sampled spring loop (no simulation).
quatasc_add_gtest(task_adaptive_force_gain_test
  SOURCES adaptive_force_gain_test.cpp
  LIBS quatasc_task LABELS task)
