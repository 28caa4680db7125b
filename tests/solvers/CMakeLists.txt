# Solver tests: conformance of every backend (one test body over the registry's names),
# Maros–Meszaros, and the pinv / ipopt / registry specifics. The active-set backend's own
# tests live in active_set/ (its engineer's folder).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/active_set/CMakeLists.txt)
  add_subdirectory(active_set)
endif()
add_subdirectory(hierarchy)

quatasc_add_gtest(solver_conformance_test
  SOURCES conformance_test.cpp conformance_problems.cpp
  LIBS quatasc_solvers
  LABELS solvers)

quatasc_add_gtest(solver_maros_meszaros_test
  SOURCES maros_meszaros_test.cpp
  LIBS quatasc_solvers quatasc_qp
  LABELS solvers)

quatasc_add_gtest(pinv_solver_test
  SOURCES pinv_solver_test.cpp
  LIBS quatasc_solver_pinv
  LABELS solvers)
target_include_directories(pinv_solver_test PRIVATE ${PROJECT_SOURCE_DIR}/tests)

quatasc_add_gtest(ipopt_solver_test
  SOURCES ipopt_solver_test.cpp
  LIBS quatasc_solver_ipopt
  LABELS solvers)

quatasc_add_gtest(solver_registry_test
  SOURCES registry_test.cpp
  LIBS quatasc_solvers
  LABELS solvers)

quatasc_add_gtest(solver_settings_test
  SOURCES solver_settings_test.cpp
  LIBS quatasc_solvers
  LABELS solvers)
