# Tests of the active-set backend (added by tests/solvers/CMakeLists.txt).
quatasc_add_gtest(active_set_test
  SOURCES active_set_random_test.cpp active_set_api_test.cpp random_qp.cpp
  LIBS quatasc_solver_active_set quatasc_robot quatasc_urdf
  LABELS solvers)

quatasc_add_gtest(active_set_maros_meszaros_test
  SOURCES active_set_maros_meszaros_test.cpp
  LIBS quatasc_solver_active_set
  LABELS solvers)

quatasc_add_gtest(active_set_estop_test
  SOURCES active_set_estop_test.cpp
  LIBS quatasc_solver_active_set quatasc_test_fixtures
  LABELS solvers)
