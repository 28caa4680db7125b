# qp/ data types and tools: the .qp reader, kkt_residuals, and the controller's QP
# formulation (controller/velocity_qp.hpp, which fills a qp::Problem).
quatasc_add_gtest(qp_file_test
  SOURCES qp_file_test.cpp
  LIBS quatasc_qp
  LABELS qp)

quatasc_add_gtest(qp_problem_test
  SOURCES problem_test.cpp
  LIBS quatasc_qp
  LABELS qp)

quatasc_add_gtest(velocity_qp_test
  SOURCES velocity_qp_test.cpp velocity_qp_rows_test.cpp
  LIBS quatasc_controller quatasc_solvers
  LABELS qp)
