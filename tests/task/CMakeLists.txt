quatasc_add_gtest(task_tests
  SOURCES estop_constraints_test.cpp
  LIBS quatasc_task quatasc_robot quatasc_urdf LABELS task)
