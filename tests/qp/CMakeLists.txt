# qp/ data types and tools: the .qp reader and kkt_residuals (the controller's QP
# formulation, controller/velocity_qp.hpp, is tested in tests/controller/).
quatasc_add_gtest(qp_file_test
  SOURCES qp_file_test.cpp
  LIBS quatasc_qp
  LABELS qp)
target_compile_definitions(qp_file_test PRIVATE QUATASC_TEST_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")

quatasc_add_gtest(qp_file_hierarchy_test
  SOURCES qp_file_hierarchy_test.cpp
  LIBS quatasc_qp
  LABELS qp)

quatasc_add_gtest(qp_problem_test
  SOURCES problem_test.cpp
  LIBS quatasc_qp
  LABELS qp)

# `quatasc-qp bench` counts `objective inf` files right (bench_infeasible.cmake).
if(TARGET quatasc-qp)
  add_test(NAME qp.bench_counts_infeasible_references
    COMMAND ${CMAKE_COMMAND} -DQP=$<TARGET_FILE:quatasc-qp> -DDIR=${CMAKE_CURRENT_SOURCE_DIR}/bench_infeasible
            -DOUT=${CMAKE_CURRENT_BINARY_DIR}/bench_infeasible -DWITH_IPOPT=${QUATASC_WITH_IPOPT}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/bench_infeasible.cmake)
  set_tests_properties(qp.bench_counts_infeasible_references PROPERTIES LABELS qp TIMEOUT 120)
  # --solver-setting reaches the backend, is listed by --help and refused when bad (solver_settings_cli.cmake).
  add_test(NAME qp.cli_solver_settings
    COMMAND ${CMAKE_COMMAND} -DQP=$<TARGET_FILE:quatasc-qp> -DFILE=${PROJECT_SOURCE_DIR}/data/reference/maros_meszaros/HS118.qp
            -DDIR=${CMAKE_CURRENT_SOURCE_DIR}/bench_infeasible -P ${CMAKE_CURRENT_SOURCE_DIR}/solver_settings_cli.cmake)
  set_tests_properties(qp.cli_solver_settings PROPERTIES LABELS qp TIMEOUT 120)
endif()
