# The controller layer: its QP formulation (velocity_qp.hpp, filling a qp::Problem), the
# per-sample pipeline (controller.hpp) on the e-stop task built with TaskBuilder
# (tests/task/estop_fixture.hpp), and its allocation-free step.
quatasc_add_gtest(velocity_qp_test
  SOURCES velocity_qp_test.cpp velocity_qp_rows_test.cpp
  LIBS quatasc_controller quatasc_solvers
  LABELS controller)

# One controller step allocates nothing, per real-time solver and weighting, on the e-stop
# task compiled from its file (the fixture tests/fixtures/estop_task_file.hpp).
if(TARGET quatasc_test_fixture_task_file)
  quatasc_add_gtest(controller_alloc_test
    SOURCES controller_alloc_test.cpp
    LIBS quatasc_controller quatasc_solvers quatasc_test_fixture_task_file
    LABELS controller)
endif()

quatasc_add_gtest(controller_fallback_test
  SOURCES fallback_test.cpp sample_kinematics_test.cpp one_solver_test.cpp
  LIBS quatasc_controller quatasc_solvers quatasc_urdf
  LABELS controller)

# The built-in weightings on the IRB140 and the Panda (six and seven joints).
quatasc_add_gtest(controller_weighting_test
  SOURCES weighting_test.cpp
  LIBS quatasc_controller quatasc_urdf
  LABELS controller)

# Priorities and redundancy criteria (the hierarchical controller) on the e-stop task:
# gradients against finite differences, level-1 exactness, the effect of each criterion.
if(TARGET quatasc_test_fixture_task_file)
  quatasc_add_gtest(controller_redundancy_test
    SOURCES redundancy_test.cpp
    LIBS quatasc_controller quatasc_solvers quatasc_test_fixture_task_file
    LABELS controller)
endif()
